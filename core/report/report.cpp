#include "core/report/report.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "core/features/features.h"
#include "core/quality/quality.h"
#include "core/report/assets.h"
#include "core/util/errors.h"
#include "core/util/json.h"

namespace remesh::report {
namespace {

constexpr double kDeg = 180.0 / M_PI;

/// JSON string literal; `<` as \u003c so that no "</script>" can close the data element.
std::string quote(std::string_view s) { return json_quote(s, /*html_safe=*/true); }

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

std::string base64(const void* data, size_t n) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string r;
  r.reserve((n + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const uint32_t v = (uint32_t{b[i]} << 16) | (uint32_t{b[i + 1]} << 8) | b[i + 2];
    for (int k = 3; k >= 0; --k) r += kAlphabet[(v >> (6 * k)) & 63];
  }
  if (i < n) {
    const uint32_t v = (uint32_t{b[i]} << 16) | (i + 1 < n ? uint32_t{b[i + 1]} << 8 : 0);
    r += kAlphabet[(v >> 18) & 63];
    r += kAlphabet[(v >> 12) & 63];
    r += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    r += '=';
  }
  return r;
}

template <class T>
std::string base64(const std::vector<T>& v) {
  static_assert(sizeof(T) == 4);  // float32 / uint32, little-endian like every target we build
  return base64(v.data(), v.size() * sizeof(T));
}

/// Smallest interior angle of a triangle, degrees (0 for a degenerate one).
double min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  const std::array<Vec3, 3> p{a, b, c};
  double m = 180;
  for (int k = 0; k < 3; ++k) {
    const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
    const double nu = u.norm(), nw = w.norm();
    if (nu == 0 || nw == 0) return 0;
    m = std::min(m, std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0)) * kDeg);
  }
  return m;
}

std::array<Vec3, 3> corners(const TriMesh& mesh, FaceHandle f) {
  std::array<Vec3, 3> p;
  int k = 0;
  for (auto v : mesh.fv_range(f)) p[k++] = mesh.point(v);
  return p;
}

/// Histogram of every interior angle in bins of `bin` degrees over [0, 180].
std::vector<int64_t> angle_histogram(const TriMesh& mesh, double bin) {
  std::vector<int64_t> h(static_cast<size_t>(std::lround(180 / bin)), 0);
  for (auto f : mesh.faces()) {
    const auto p = corners(mesh, f);
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double d = u.norm() * w.norm();
      if (d == 0) continue;
      const double a = std::acos(std::clamp(u.dot(w) / d, -1.0, 1.0)) * kDeg;
      h[std::min(h.size() - 1, static_cast<size_t>(a / bin))]++;
    }
  }
  return h;
}

/// Vertex clustering on a grid of cell `cell`: the cluster of every vertex.
std::vector<uint32_t> cluster(const TriMesh& mesh, const Eigen::AlignedBox3d& box, double cell,
                              size_t& n_clusters) {
  std::unordered_map<uint64_t, uint32_t> ids;
  std::vector<uint32_t> of(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3 q = (mesh.point(v) - box.min()) / cell;
    const uint64_t key = (static_cast<uint64_t>(q[0]) << 42) ^ (static_cast<uint64_t>(q[1]) << 21) ^
                         static_cast<uint64_t>(q[2]);
    auto [it, added] = ids.try_emplace(key, static_cast<uint32_t>(ids.size()));
    of[v.idx()] = it->second;
  }
  n_clusters = ids.size();
  return of;
}

}  // namespace

DisplayMesh display_mesh(const TriMesh& mesh, const shapes::ImplicitSurface* reference,
                         size_t max_faces) {
  DisplayMesh d;
  d.source_faces = mesh.n_faces();
  const size_t nv = mesh.n_vertices();
  // Per-face values on the full mesh.
  std::vector<float> face_angle(mesh.n_faces()), face_error;
  std::vector<float> vertex_error;
  if (reference) {
    vertex_error.resize(nv);
    for (auto v : mesh.vertices())
      vertex_error[v.idx()] =
          static_cast<float>((mesh.point(v) - reference->closest_point(mesh.point(v))).norm());
    face_error.resize(mesh.n_faces());
  }
  for (auto f : mesh.faces()) {
    const auto p = corners(mesh, f);
    face_angle[f.idx()] = static_cast<float>(min_angle_deg(p[0], p[1], p[2]));
    if (reference) {
      const Vec3 c = (p[0] + p[1] + p[2]) / 3;
      float e = static_cast<float>((c - reference->closest_point(c)).norm());
      for (auto v : mesh.fv_range(f)) e = std::max(e, vertex_error[v.idx()]);
      face_error[f.idx()] = e;
    }
  }
  std::vector<std::pair<uint32_t, uint32_t>> features;
  if (mesh.has_edge_status())
    for (auto e : mesh.edges())
      if (features::is_feature(mesh, e))
        features.emplace_back(mesh.from_vertex_handle(mesh.halfedge_handle(e, 0)).idx(),
                              mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)).idx());

  if (mesh.n_faces() <= max_faces) {
    d.positions.reserve(3 * nv);
    for (auto v : mesh.vertices())
      for (int k = 0; k < 3; ++k) d.positions.push_back(static_cast<float>(mesh.point(v)[k]));
    d.indices.reserve(3 * mesh.n_faces());
    for (auto f : mesh.faces())
      for (auto v : mesh.fv_range(f)) d.indices.push_back(static_cast<uint32_t>(v.idx()));
    d.face_min_angle = std::move(face_angle);
    d.face_error = std::move(face_error);
    for (auto [a, b] : features) d.feature_edges.insert(d.feature_edges.end(), {a, b});
    return d;
  }

  // Decimated display: cluster vertices on a grid, coarser until few enough faces remain.
  d.decimated = true;
  Eigen::AlignedBox3d box;
  for (auto v : mesh.vertices()) box.extend(mesh.point(v));
  double area = 0;
  for (auto f : mesh.faces()) {
    const auto p = corners(mesh, f);
    area += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
  }
  double cell = std::sqrt(2 * area / static_cast<double>(max_faces));
  if (!(cell > 0)) cell = box.diagonal().norm() * 1e-3 + 1e-30;
  for (int attempt = 0; attempt < 12; ++attempt, cell *= 1.25) {
    size_t nc = 0;
    const auto of = cluster(mesh, box, cell, nc);
    // Worst value of the faces around each cluster: a bad triangle stays visible.
    std::vector<float> cl_angle(nc, 180.f), cl_error(reference ? nc : 0, 0.f);
    std::vector<double> sum(3 * nc, 0.0);
    std::vector<uint32_t> count(nc, 0);
    for (auto v : mesh.vertices()) {
      const uint32_t c = of[v.idx()];
      for (int k = 0; k < 3; ++k) sum[3 * c + k] += mesh.point(v)[k];
      ++count[c];
    }
    for (auto f : mesh.faces())
      for (auto v : mesh.fv_range(f)) {
        const uint32_t c = of[v.idx()];
        cl_angle[c] = std::min(cl_angle[c], face_angle[f.idx()]);
        if (reference) cl_error[c] = std::max(cl_error[c], face_error[f.idx()]);
      }
    d.indices.clear();
    d.face_min_angle.clear();
    d.face_error.clear();
    std::unordered_map<uint64_t, char> seen;
    for (auto f : mesh.faces()) {
      std::array<uint32_t, 3> c;
      int k = 0;
      for (auto v : mesh.fv_range(f)) c[k++] = of[v.idx()];
      if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
      std::array<uint32_t, 3> s = c;
      std::sort(s.begin(), s.end());
      const uint64_t key = (uint64_t{s[0]} * 0x9E3779B97F4A7C15ull) ^ (uint64_t{s[1]} << 32) ^ s[2];
      if (!seen.emplace(key, 0).second) continue;
      d.indices.insert(d.indices.end(), c.begin(), c.end());
      d.face_min_angle.push_back(std::min({cl_angle[c[0]], cl_angle[c[1]], cl_angle[c[2]]}));
      if (reference)
        d.face_error.push_back(std::max({cl_error[c[0]], cl_error[c[1]], cl_error[c[2]]}));
    }
    if (d.indices.size() / 3 > max_faces && attempt + 1 < 12) continue;
    d.positions.resize(3 * nc);
    for (size_t c = 0; c < nc; ++c)
      for (int k = 0; k < 3; ++k)
        d.positions[3 * c + k] = static_cast<float>(sum[3 * c + k] / std::max<uint32_t>(1, count[c]));
    d.feature_edges.clear();
    std::unordered_map<uint64_t, char> seen_edges;
    for (auto [a, b] : features) {
      uint32_t ca = of[a], cb = of[b];
      if (ca == cb) continue;
      if (ca > cb) std::swap(ca, cb);
      if (seen_edges.emplace((uint64_t{ca} << 32) | cb, 0).second)
        d.feature_edges.insert(d.feature_edges.end(), {ca, cb});
    }
    break;
  }
  return d;
}

std::vector<std::pair<std::string, std::string>> option_rows(const pipeline::JobOptions& o) {
  // Every option of the table, by its CLI flag; the sizing options only where sizing is on,
  // the evolve options only with evolve.
  const bool sizing = o.tolerance > 0 || o.tolerance_rel > 0;
  std::vector<std::pair<std::string, std::string>> r;
  for (const auto& spec : pipeline::job_option_table()) {
    const std::string_view n = spec.name;
    if ((n == "min_edge" || n == "max_edge" || n == "gradation") && !sizing) continue;
    if ((n == "evolve_dt" || n == "adapt_every") && o.evolve_time == 0) continue;
    const auto value = pipeline::get_option(o, spec);
    std::string text = pipeline::option_text(value);
    if (const auto* pairs = std::get_if<pipeline::IndexPairs>(&value))
      text = std::to_string(pairs->size()) + " explicit edges";
    else if (const auto* x = std::get_if<double>(&value))
      text = number(*x);
    if (text.empty()) text = "none";
    if (n == "adapt") text = pipeline::adapts(o) ? "true" : "false";
    r.emplace_back(spec.flag.empty() ? pipeline::option_long_flag(spec).substr(2)
                                     : std::string(spec.flag),
                   text);
  }
  r.emplace_back("max-iterations", std::to_string(o.max_iterations));
  return r;
}

namespace {

std::string mesh_json(const DisplayMesh& d) {
  std::string s = "{\"positions\":\"" + base64(d.positions) + "\",\"indices\":\"" +
                  base64(d.indices) + "\",\"face_min_angle\":\"" + base64(d.face_min_angle) +
                  "\",\"feature_edges\":\"" + base64(d.feature_edges) + "\"";
  if (!d.face_error.empty()) s += ",\"face_error\":\"" + base64(d.face_error) + "\"";
  s += ",\"display_faces\":" + std::to_string(d.indices.size() / 3) +
       ",\"source_faces\":" + std::to_string(d.source_faces) +
       ",\"decimated\":" + (d.decimated ? "true" : "false") + "}";
  return s;
}

std::string counts_json(const std::string& name, const TriMesh& m) {
  return "{\"name\":" + quote(name) + ",\"vertices\":" + std::to_string(m.n_vertices()) +
         ",\"faces\":" + std::to_string(m.n_faces()) + "}";
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string escape_lt(std::string s) {  // the metrics' JSON lines: '<' only inside strings
  std::string r;
  r.reserve(s.size());
  for (char c : s) r += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return r;
}

void replace_once(std::string& s, std::string_view marker, std::string_view with) {
  const size_t at = s.find(marker);
  if (at == std::string::npos)
    throw std::logic_error("report template: marker " + std::string(marker) + " missing");
  s.replace(at, marker.size(), with);
}

}  // namespace

std::string report_html(const TriMesh& input, const pipeline::JobResult& result,
                        const pipeline::JobOptions& options, const ReportOptions& report) {
  std::unique_ptr<shapes::ImplicitSurface> reference;
  if (!options.reference.empty()) reference = shapes::parse_reference(options.reference);
  // The input with the job's feature model, as the pipeline saw it.
  TriMesh in = input;
  in.request_vertex_status();
  in.request_edge_status();
  in.request_face_status();
  in.request_halfedge_status();
  in.garbage_collection();
  features::FeatureOptions fo;
  fo.feature_angle_deg = options.feature_angle_deg;
  fo.edges = options.feature_edges;
  try {
    features::mark_features(in, fo);
  } catch (const std::exception&) {
    features::clear_features(in);  // the pipeline already reported why
  }
  const DisplayMesh din = display_mesh(in, nullptr, report.max_display_faces);
  const DisplayMesh dout = display_mesh(result.mesh, reference.get(), report.max_display_faces);

  constexpr double kBin = 2.5;
  const auto list = [](const std::vector<int64_t>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) {
      if (i) s += ',';
      s += std::to_string(v[i]);
    }
    return s + "]";
  };
  std::string j = "{";
  j += "\"title\":" + quote(report.input_name);
  j += ",\"created\":" + quote(utc_now());
  j += ",\"status\":\"ok\"";
  j += ",\"input\":" + counts_json(report.input_name, in);
  j += ",\"output\":" + counts_json(report.output_name, result.mesh);
  j += ",\"options\":{";
  const auto rows = option_rows(options);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i) j += ',';
    j += quote(rows[i].first) + ":" + quote(rows[i].second);
  }
  j += "},\"timings\":[";
  for (size_t i = 0; i < result.timings.size(); ++i)
    j += std::string(i ? "," : "") + "{\"stage\":" + quote(result.timings[i].stage) +
         ",\"seconds\":" + number(result.timings[i].seconds) +
         ",\"iterations\":" + std::to_string(result.timings[i].iterations) + "}";
  j += "],\"warnings\":[";
  for (size_t i = 0; i < result.warnings.size(); ++i) {
    if (i) j += ',';
    j += quote(result.warnings[i]);
  }
  j += "],\"records\":[";
  for (const auto& m : result.history) j += escape_lt(pipeline::to_json(m)) + ",";
  j += escape_lt(pipeline::to_json(result.summary));
  j += "],\"histogram\":{\"bin_deg\":" + number(kBin) +
       ",\"input\":" + list(angle_histogram(in, kBin)) +
       ",\"output\":" + list(angle_histogram(result.mesh, kBin)) + "}";
  j += ",\"meshes\":{\"input\":" + mesh_json(din) + ",\"output\":" + mesh_json(dout) + "}";
  if (!options.reference.empty()) j += ",\"reference\":" + quote(options.reference);
  j += "}";

  std::string html(assets::report_template());
  replace_once(html, "/*@THREE_JS@*/", assets::three_js());
  replace_once(html, "/*@ORBIT_JS@*/", assets::orbit_controls_js());
  replace_once(html, "/*@REPORT_DATA@*/", j);
  return html;
}

}  // namespace remesh::report
