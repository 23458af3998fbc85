#include "core/refine/high_order_io.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <vector>

#include "core/util/errors.h"

namespace remesh::refine {
namespace {

int nodes_per_element(int order) { return (order + 1) * (order + 2) / 2; }

int order_from_gmsh(int type) {
  return type == 2 ? 1 : type == 9 ? 2 : type == 21 ? 3 : 0;
}
int order_from_vtk(int type, int npts) {
  if (type == 5) return 1;
  if (type == 22) return 2;
  if (type == 69) return npts == 3 ? 1 : npts == 6 ? 2 : npts == 10 ? 3 : 0;
  return 0;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InvalidInput("cannot open '" + path + "' for writing");
  out << text;
  if (!out) throw InvalidInput("cannot write '" + path + "'");
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("cannot open '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void expect(std::istream& in, const std::string& token, const char* where) {
  std::string t;
  if (!(in >> t) || t != token)
    throw InvalidInput(std::string("msh: expected ") + token + " in " + where + ", got '" + t + "'");
}

/// Text between <tag ...> (containing attr) and the next '</'.
std::string xml_array(const std::string& s, const std::string& name) {
  const size_t at = s.find("Name=\"" + name + "\"");
  if (at == std::string::npos) throw InvalidInput("vtu: no DataArray " + name);
  const size_t begin = s.find('>', at);
  const size_t end = s.find("</", begin);
  if (begin == std::string::npos || end == std::string::npos)
    throw InvalidInput("vtu: unterminated DataArray " + name);
  return s.substr(begin + 1, end - begin - 1);
}

template <class T>
std::vector<T> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<T> v;
  T x;
  while (in >> x) v.push_back(x);
  return v;
}

}  // namespace

const std::vector<std::string>& refined_format_names() {
  static const std::vector<std::string> names{"msh", "vtu"};
  return names;
}

int gmsh_element_type(int order) {
  if (order == 1) return 2;
  if (order == 2) return 9;
  if (order == 3) return 21;
  throw InvalidInput("gmsh: triangle order must be 1..3");
}

int vtk_cell_type(int order) {
  if (order == 1) return 5;
  if (order == 2) return 22;
  if (order == 3) return 69;
  throw InvalidInput("vtk: triangle order must be 1..3");
}

std::string msh_string(const HighOrderMesh& m) {
  const int type = gmsh_element_type(m.order);
  std::ostringstream o;
  o << std::setprecision(17);
  Eigen::AlignedBox3d box;
  for (const Vec3& x : m.nodes) box.extend(x);
  if (m.nodes.empty()) box.extend(Vec3::Zero());
  const size_t nn = m.nodes.size(), ne = m.elements.size();
  o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  o << "$Entities\n0 0 1 0\n1 " << box.min().x() << ' ' << box.min().y() << ' ' << box.min().z()
    << ' ' << box.max().x() << ' ' << box.max().y() << ' ' << box.max().z() << " 0 0\n$EndEntities\n";
  o << "$Nodes\n1 " << nn << " 1 " << nn << "\n2 1 0 " << nn << '\n';
  for (size_t i = 0; i < nn; ++i) o << i + 1 << '\n';
  for (const Vec3& x : m.nodes) o << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  o << "$EndNodes\n$Elements\n1 " << ne << " 1 " << ne << "\n2 1 " << type << ' ' << ne << '\n';
  for (size_t e = 0; e < ne; ++e) {
    o << e + 1;
    for (int k : m.elements[e]) o << ' ' << k + 1;
    o << '\n';
  }
  o << "$EndElements\n";
  return o.str();
}

std::string vtu_string(const HighOrderMesh& m) {
  const int type = vtk_cell_type(m.order);
  std::ostringstream o;
  o << std::setprecision(17);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
    << "<Piece NumberOfPoints=\"" << m.nodes.size() << "\" NumberOfCells=\"" << m.elements.size()
    << "\">\n<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (const Vec3& x : m.nodes) o << x.x() << ' ' << x.y() << ' ' << x.z() << '\n';
  o << "</DataArray>\n</Points>\n<Cells>\n"
       "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& el : m.elements) {
    for (size_t k = 0; k < el.size(); ++k) o << (k ? " " : "") << el[k];
    o << '\n';
  }
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  int64_t off = 0;
  for (const auto& el : m.elements) o << (off += static_cast<int64_t>(el.size())) << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t e = 0; e < m.elements.size(); ++e) o << type << '\n';
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return o.str();
}

void write_msh(const HighOrderMesh& mesh, const std::string& path) {
  write_file(path, msh_string(mesh));
}
void write_vtu(const HighOrderMesh& mesh, const std::string& path) {
  write_file(path, vtu_string(mesh));
}

HighOrderMesh read_msh(const std::string& path) {
  std::istringstream in(read_file(path));
  HighOrderMesh m;
  m.order = 0;
  std::map<long, int> index;  // node tag -> 0-based index
  std::string sec;
  bool version_ok = false;
  while (in >> sec) {
    if (sec == "$MeshFormat") {
      std::string ver;
      int file_type = -1, dsize = 0;
      in >> ver >> file_type >> dsize;
      if (ver != "4.1" || file_type != 0) throw InvalidInput("msh: only 4.1 ASCII is supported");
      version_ok = true;
      expect(in, "$EndMeshFormat", "$MeshFormat");
    } else if (sec == "$Nodes") {
      long nblocks = 0, nnodes = 0, tmin = 0, tmax = 0;
      if (!(in >> nblocks >> nnodes >> tmin >> tmax)) throw InvalidInput("msh: bad $Nodes header");
      for (long b = 0; b < nblocks; ++b) {
        int dim = 0, tag = 0, param = 0;
        long n = 0;
        if (!(in >> dim >> tag >> param >> n) || param != 0)
          throw InvalidInput("msh: bad node block (parametric nodes unsupported)");
        std::vector<long> tags(n);
        for (long& t : tags) in >> t;
        for (long i = 0; i < n; ++i) {
          Vec3 x;
          if (!(in >> x.x() >> x.y() >> x.z())) throw InvalidInput("msh: bad node coordinates");
          index[tags[i]] = static_cast<int>(m.nodes.size());
          m.nodes.push_back(x);
        }
      }
      expect(in, "$EndNodes", "$Nodes");
    } else if (sec == "$Elements") {
      long nblocks = 0, nel = 0, tmin = 0, tmax = 0;
      if (!(in >> nblocks >> nel >> tmin >> tmax)) throw InvalidInput("msh: bad $Elements header");
      for (long b = 0; b < nblocks; ++b) {
        int dim = 0, tag = 0, type = 0;
        long n = 0;
        if (!(in >> dim >> tag >> type >> n)) throw InvalidInput("msh: bad element block");
        const int order = order_from_gmsh(type);
        std::string line;
        std::getline(in, line);
        for (long i = 0; i < n; ++i) {
          if (!std::getline(in, line)) throw InvalidInput("msh: truncated element block");
          if (order == 0) continue;  // not a triangle: skip
          if (m.order != 0 && m.order != order) throw InvalidInput("msh: mixed triangle orders");
          m.order = order;
          std::istringstream ls(line);
          long etag = 0, t = 0;
          ls >> etag;
          std::vector<int> el;
          while (ls >> t) {
            const auto it = index.find(t);
            if (it == index.end()) throw InvalidInput("msh: element references unknown node");
            el.push_back(it->second);
          }
          if (static_cast<int>(el.size()) != nodes_per_element(order))
            throw InvalidInput("msh: wrong node count in element " + std::to_string(etag));
          m.elements.push_back(std::move(el));
        }
      }
      expect(in, "$EndElements", "$Elements");
    } else if (!sec.empty() && sec[0] == '$' && sec.rfind("$End", 0) != 0) {
      const std::string end = "$End" + sec.substr(1);
      std::string t;
      while (in >> t && t != end) {}
    }
  }
  if (!version_ok) throw InvalidInput("msh: no $MeshFormat section");
  return m;
}

HighOrderMesh read_vtu(const std::string& path) {
  const std::string s = read_file(path);
  HighOrderMesh m;
  const auto pts = numbers<double>(xml_array(s, "Points"));
  const auto conn = numbers<long>(xml_array(s, "connectivity"));
  const auto offs = numbers<long>(xml_array(s, "offsets"));
  const auto types = numbers<int>(xml_array(s, "types"));
  if (pts.size() % 3 != 0 || offs.size() != types.size())
    throw InvalidInput("vtu: inconsistent array sizes");
  for (size_t i = 0; i < pts.size(); i += 3) m.nodes.emplace_back(pts[i], pts[i + 1], pts[i + 2]);
  long prev = 0;
  m.order = 0;
  for (size_t c = 0; c < offs.size(); ++c) {
    const long n = offs[c] - prev;
    const int order = order_from_vtk(types[c], static_cast<int>(n));
    if (order == 0 || n != nodes_per_element(order) || offs[c] > static_cast<long>(conn.size()))
      throw InvalidInput("vtu: cell " + std::to_string(c) + " is not a supported triangle");
    if (m.order != 0 && order != m.order) throw InvalidInput("vtu: mixed cell orders");
    m.order = order;
    std::vector<int> el;
    for (long k = prev; k < offs[c]; ++k) {
      if (conn[k] < 0 || conn[k] >= static_cast<long>(m.nodes.size()))
        throw InvalidInput("vtu: connectivity out of range");
      el.push_back(static_cast<int>(conn[k]));
    }
    m.elements.push_back(std::move(el));
    prev = offs[c];
  }
  return m;
}

}  // namespace remesh::refine
