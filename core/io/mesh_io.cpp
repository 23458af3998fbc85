#include "core/io/mesh_io.h"

#include <fstream>
#include <iterator>
#include <new>
#include <string>

#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}

/// Rethrows the current decode/encode exception with "path: " in front, same type.
[[noreturn]] void rethrow_with_path(const std::string& path) {
  try {
    throw;
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  } catch (const TopologyError& e) {
    throw TopologyError(path + ": " + e.what());
  } catch (const LimitExceeded& e) {
    throw LimitExceeded(path + ": " + e.what());
  }
}

}  // namespace

MeshFormat format_from_path(std::string_view path) {
  const size_t dot = path.rfind('.');
  const size_t slash = path.find_last_of("/\\");
  if (dot != std::string_view::npos && (slash == std::string_view::npos || dot > slash)) {
    const std::string ext = lower(path.substr(dot + 1));
    if (ext == "obj") return MeshFormat::obj;
    if (ext == "drc") return MeshFormat::draco;
    if (ext == "ply") return MeshFormat::ply;
    if (ext == "off") return MeshFormat::off;
    if (ext == "stl") return MeshFormat::stl;
    if (ext == "glb" || ext == "gltf") return MeshFormat::glb;
  }
  throw InvalidInput(
      std::string(path) +
      ": unknown mesh file extension (expected .obj .drc .ply .off .stl .glb .gltf)");
}

std::string_view format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::obj: return "obj";
    case MeshFormat::draco: return "draco";
    case MeshFormat::ply: return "ply";
    case MeshFormat::off: return "off";
    case MeshFormat::stl: return "stl";
    case MeshFormat::glb: return "glb";
  }
  return "unknown";
}

MeshFormat parse_format(std::string_view name) {
  const std::string n = lower(name);
  if (n == "obj") return MeshFormat::obj;
  if (n == "draco" || n == "drc") return MeshFormat::draco;
  if (n == "ply") return MeshFormat::ply;
  if (n == "off") return MeshFormat::off;
  if (n == "stl") return MeshFormat::stl;
  if (n == "glb") return MeshFormat::glb;
  throw InvalidInput("unknown mesh format '" + std::string(name) +
                     "' (expected obj, draco, ply, off, stl, glb)");
}

std::vector<MeshFormat> readable_formats() {
  return {MeshFormat::obj, MeshFormat::draco, MeshFormat::ply,
          MeshFormat::off, MeshFormat::stl,   MeshFormat::glb};
}

std::vector<MeshFormat> writable_formats() { return readable_formats(); }

TriMesh decode_mesh(std::string_view bytes, MeshFormat format, const DecodeOptions& options,
                    DecodeReport* report) {
  if (report) *report = DecodeReport{};
  const std::string name = format == MeshFormat::obj     ? "OBJ"
                           : format == MeshFormat::draco ? "Draco"
                           : format == MeshFormat::ply   ? "PLY"
                           : format == MeshFormat::off   ? "OFF"
                           : format == MeshFormat::glb   ? "glTF"
                                                         : "STL";
  try {
    switch (format) {
      case MeshFormat::obj: return detail::decode_obj(bytes, options, report);
      case MeshFormat::draco: return detail::decode_draco(bytes, options, report);
      case MeshFormat::glb: return detail::decode_glb(bytes, options, report);
      case MeshFormat::ply:
      case MeshFormat::off:
      case MeshFormat::stl: return detail::decode_openmesh(bytes, format, options, report);
    }
  } catch (const InvalidInput&) {
    throw;
  } catch (const TopologyError&) {
    throw;
  } catch (const LimitExceeded&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw LimitExceeded(name + ": out of memory decoding " + std::to_string(bytes.size()) +
                        " bytes");
  } catch (const std::exception& e) {
    throw InvalidInput(name + ": decoder error: " + e.what());
  }
  throw InvalidInput("decode_mesh: unknown format");
}

std::string encode_mesh(const TriMesh& mesh, MeshFormat format, const EncodeOptions& options) {
  switch (format) {
    case MeshFormat::obj: return detail::encode_obj(mesh);
    case MeshFormat::draco: return detail::encode_draco(mesh, options);
    case MeshFormat::glb: return detail::encode_glb(mesh, options);
    case MeshFormat::ply:
    case MeshFormat::off:
    case MeshFormat::stl: return detail::encode_openmesh(mesh, format, options);
  }
  throw InvalidInput("encode_mesh: unknown format");
}

TriMesh read_mesh_file(const std::string& path, const DecodeOptions& options,
                       DecodeReport* report) {
  const MeshFormat format = format_from_path(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw InvalidInput(path + ": cannot determine file size");
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<size_t>(size), '\0');
  if (!in.read(bytes.data(), size)) throw InvalidInput(path + ": read error");
  try {
    return decode_mesh(bytes, format, options, report);
  } catch (...) {
    rethrow_with_path(path);
  }
}

void write_mesh_file(const TriMesh& mesh, const std::string& path, const EncodeOptions& options) {
  const MeshFormat format = format_from_path(path);
  if (lower(path).ends_with(".gltf"))
    throw InvalidInput(path + ": glTF output is binary only: write a .glb file");
  std::string bytes;
  try {
    bytes = encode_mesh(mesh, format, options);
  } catch (...) {
    rethrow_with_path(path);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InvalidInput(path + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw InvalidInput(path + ": write error");
}

}  // namespace remesh::io
