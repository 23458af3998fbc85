// The one translation unit that compiles tinygltf (Debian's /usr/include/tiny_gltf.h 2.7.0,
// which parses JSON with the system nlohmann json): glTF bytes -> gltf::Document, and
// gltf::GlbContent -> GLB bytes.
//
// Why hidden visibility: libdraco.so.7 (Debian's draco 1.5.5) exports its own compiled copy of
// tinygltf, an older version whose tinygltf::Sampler still has the `wrapR` member (320 bytes
// instead of 2.7.0's 312) and whose image-writer callback has the pre-2.7 signature. A
// tinygltf::Model filled by one copy and destroyed by the other frees garbage (the crash of
// every glTF asset with a texture sampler). With the header inside
// `#pragma GCC visibility push(hidden)` every tinygltf and nlohmann symbol of this file binds
// inside the executable at link time (no PLT entry, nothing in .dynsym), so our calls cannot
// reach libdraco's copy and libdraco's internal calls cannot reach ours. No other file includes
// tiny_gltf.h or a draco glTF header.
#include "core/io/gltf_document.h"

// Standard headers tinygltf and nlohmann json use, included with default visibility first.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/util/errors.h"

#pragma GCC visibility push(hidden)
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE        // images are kept as bytes, never decoded
#define TINYGLTF_NO_STB_IMAGE_WRITE  // and never encoded
#define TINYGLTF_NO_EXTERNAL_IMAGE   // an image URI that is not data: is left unread
#define TINYGLTF_NO_FS               // no file system code at all; see no_files() below
#include <tiny_gltf.h>
#pragma GCC visibility pop

namespace remesh::io::detail::gltf {
namespace {

using Json = nlohmann::json;

constexpr int kMaxJsonDepth = 64;

[[noreturn]] void fail(const std::string& what) { throw InvalidInput("glTF: " + what); }

/// Text from the file as it may appear in a one-line message: control characters become '?',
/// and it is cut after `max` bytes.
std::string printable(const std::string& s, size_t max = 80) {
  std::string r = s.substr(0, max);
  for (char& c : r)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s.size() > max ? r + "..." : r;
}

/// "accessors[3].bufferView" from the keys and indices that lead to a JSON value.
struct JsonPath {
  std::vector<std::string> parts;
  std::string text() const {
    std::string s;
    for (const auto& p : parts) s += (!p.empty() && p[0] == '[') || s.empty() ? p : "." + p;
    return s.empty() ? "the document" : s;
  }
};

/// Nesting depth (tinygltf copies `extras` and `extensions` recursively) and integers:
/// tinygltf reads most integers as int, truncating anything outside int32 (4294967296 would
/// become accessor 0), and sizes and counts as size_t. `extras` content is the application's
/// and only depth-checked.
void scan_json(const Json& v, JsonPath& path, int depth, bool in_extras) {
  if (depth > kMaxJsonDepth)
    fail("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels at " + path.text());
  if (v.is_number_integer() && !in_extras) {
    const std::string& key = path.parts.empty() ? std::string() : path.parts.back();
    const bool in_sparse =
        std::find(path.parts.begin(), path.parts.end(), "sparse") != path.parts.end();
    const bool size = !in_sparse && (key == "byteOffset" || key == "byteLength" || key == "count");
    const bool ok = v.is_number_unsigned()
                        ? v.get<uint64_t>() <= (size ? (uint64_t{1} << 53) : uint64_t{INT32_MAX})
                        : v.get<int64_t>() >= (size ? 0 : int64_t{INT32_MIN});
    if (!ok) fail(path.text() + " = " + v.dump() + ": integer out of range");
  }
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      path.parts.push_back(printable(it.key()));
      scan_json(it.value(), path, depth + 1, in_extras || it.key() == "extras");
      path.parts.pop_back();
    }
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) {
      path.parts.push_back("[" + std::to_string(i) + "]");
      scan_json(v[i], path, depth + 1, in_extras);
      path.parts.pop_back();
    }
  }
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

/// A non-negative integer member of o, or `fallback` when absent or of another type.
uint64_t uint_or(const Json& o, const char* key, uint64_t fallback) {
  const auto it = o.find(key);
  return it != o.end() && it->is_number_unsigned() ? it->get<uint64_t>() : fallback;
}

/// What must hold before tinygltf reads buffers and images: each buffer embedded (the BIN
/// chunk of a GLB or a data: URI), each buffer view inside its buffer's byteLength (tinygltf
/// reads image bytes from views unchecked, and keeps buffers exactly byteLength long).
/// External images only give a warning: they are not used.
void check_resources(const Json& root, bool binary, std::vector<std::string>& warnings) {
  std::vector<uint64_t> buffer_length;
  if (const auto b = root.find("buffers"); b != root.end() && b->is_array())
    for (size_t i = 0; i < b->size(); ++i) {
      const Json& buf = (*b)[i];
      const std::string where = "buffer " + std::to_string(i);
      if (!buf.is_object()) fail(where + " is not a JSON object");
      const auto uri = buf.find("uri");
      if (uri != buf.end() && uri->is_string() && !is_data_uri(uri->get<std::string>()))
        fail(where + " is the external file '" + printable(uri->get<std::string>()) +
             "': a job is the bytes of one file, so buffers must be embedded (convert it to "
             ".glb, or embed its buffers as data: URIs)");
      if (uri == buf.end() && !binary)
        fail(where + " has no uri (a .gltf file's buffers must be data: URIs here)");
      buffer_length.push_back(uint_or(buf, "byteLength", 0));
    }
  if (const auto v = root.find("bufferViews"); v != root.end() && v->is_array())
    for (size_t i = 0; i < v->size(); ++i) {
      const Json& view = (*v)[i];
      const std::string where = "bufferView " + std::to_string(i);
      if (!view.is_object()) fail(where + " is not a JSON object");
      const uint64_t buffer = uint_or(view, "buffer", UINT64_MAX);
      if (buffer >= buffer_length.size())
        fail(where + ": buffer " + (view.contains("buffer") ? view["buffer"].dump() : "missing") +
             " does not exist (" + std::to_string(buffer_length.size()) + " buffers)");
      const uint64_t offset = uint_or(view, "byteOffset", 0),
                     length = uint_or(view, "byteLength", 0);
      if (offset > buffer_length[buffer] || length > buffer_length[buffer] - offset)
        fail(where + ": bytes " + std::to_string(offset) + " .. " +
             std::to_string(offset + length) + " lie outside buffer " + std::to_string(buffer) +
             " (" + std::to_string(buffer_length[buffer]) + " bytes)");
    }
  if (const auto im = root.find("images"); im != root.end() && im->is_array())
    for (size_t i = 0; i < im->size(); ++i) {
      const Json& image = (*im)[i];
      const auto uri = image.is_object() ? image.find("uri") : image.end();
      if (uri != image.end() && uri->is_string() && !is_data_uri(uri->get<std::string>()))
        warnings.push_back("glTF: image " + std::to_string(i) + " is the external file '" +
                           printable(uri->get<std::string>()) + "'; not read");
    }
}

/// The material part of the document (Document::material_json, material_names, image_mime).
void read_materials(const Json& root, Document& doc) {
  Json out = Json::object();
  for (const char* key : {"materials", "textures", "samplers", "images"})
    if (const auto it = root.find(key); it != root.end() && it->is_array() && !it->empty())
      out[key] = *it;
  if (out.empty()) return;
  // Extensions the materials and textures use, declared again by the writer.
  if (const auto used = root.find("extensionsUsed"); used != root.end() && used->is_array())
    for (const Json& e : *used)
      if (e.is_string() && (e.get<std::string>().rfind("KHR_materials_", 0) == 0 ||
                            e.get<std::string>().rfind("KHR_texture_", 0) == 0 ||
                            e.get<std::string>().rfind("EXT_texture_", 0) == 0))
        out["extensionsUsed"].push_back(e);
  if (const auto m = out.find("materials"); m != out.end())
    for (const Json& mat : *m) {
      const auto name = mat.is_object() ? mat.find("name") : mat.end();
      doc.material_names.push_back(name != mat.end() && name->is_string() ? name->get<std::string>()
                                                                         : std::string());
    }
  if (const auto im = out.find("images"); im != out.end())
    for (size_t i = 0; i < im->size(); ++i) {
      Json& image = (*im)[i];
      std::string mime;
      if (!image.is_object()) {
        doc.image_mime.push_back(mime);
        continue;
      }
      if (const auto t = image.find("mimeType"); t != image.end() && t->is_string())
        mime = t->get<std::string>();
      const auto uri = image.find("uri");
      const bool data = uri != image.end() && uri->is_string() && is_data_uri(uri->get<std::string>());
      if (data && mime.empty()) {
        const std::string u = uri->get<std::string>();
        mime = u.substr(5, std::min(u.find(';'), u.find(',')) - 5);
      }
      if (data || image.contains("bufferView")) {
        image.erase("uri");
        image["bufferView"] = i;
        if (!mime.empty()) image["mimeType"] = mime;
      }
      doc.image_mime.push_back(mime);
    }
  doc.material_json = out.dump();
}

/// The JSON text of a GLB (the caller checked the header) or of a .gltf.
std::string_view json_text(std::string_view bytes, bool binary) {
  if (!binary) return bytes;
  uint32_t json_length = 0, json_type = 0;
  std::memcpy(&json_length, bytes.data() + 12, 4);
  std::memcpy(&json_type, bytes.data() + 16, 4);
  if (json_type != 0x4E4F534Au || json_length > bytes.size() - 20)
    fail("the first chunk is not a JSON chunk that fits in the file");
  return bytes.substr(20, json_length);
}

/// tinygltf 2.7 refuses an indices accessor without a buffer view, which is what every
/// KHR_draco_mesh_compression primitive has (its indices are in the Draco bitstream): such
/// `indices` are taken out of the JSON that tinygltf reads and kept in `out` by (mesh,
/// primitive). @return whether the JSON changed.
bool set_aside_draco_indices(Json& root, std::map<std::pair<size_t, size_t>, int>& out) {
  const auto meshes = root.find("meshes");
  if (meshes == root.end() || !meshes->is_array()) return false;
  for (size_t m = 0; m < meshes->size(); ++m) {
    Json& mesh = (*meshes)[m];
    const auto prims = mesh.is_object() ? mesh.find("primitives") : mesh.end();
    if (prims == mesh.end() || !prims->is_array()) continue;
    for (size_t p = 0; p < prims->size(); ++p) {
      Json& prim = (*prims)[p];
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
          !prim["extensions"].contains("KHR_draco_mesh_compression"))
        continue;
      const auto idx = prim.find("indices");
      if (idx == prim.end()) continue;
      out[{m, p}] = idx->is_number_integer() ? idx->get<int>() : -2;  // -2: not an index
      prim.erase("indices");
    }
  }
  return !out.empty();
}

/// The GLB `bytes` with its JSON chunk replaced by `json` (the chunks after it kept as they are).
std::string glb_with_json(std::string_view bytes, std::string json) {
  uint32_t old_length = 0;
  std::memcpy(&old_length, bytes.data() + 12, 4);
  const std::string_view rest = bytes.substr(20 + size_t{old_length});
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const auto total = static_cast<uint32_t>(20 + json.size() + rest.size());
  const auto json_length = static_cast<uint32_t>(json.size());
  std::string out(bytes.substr(0, 8));
  out.append(reinterpret_cast<const char*>(&total), 4);
  out.append(reinterpret_cast<const char*>(&json_length), 4);
  out.append("JSON", 4);
  out += json;
  out.append(rest.data(), rest.size());
  return out;
}

// File system callbacks: tinygltf gets none that reach the disk (check_resources has refused
// external buffers already; these make sure).
bool no_file_exists(const std::string&, void*) { return false; }
std::string no_expand(const std::string& path, void*) { return path; }
bool no_read(std::vector<unsigned char>*, std::string* err, const std::string& path, void*) {
  if (err) *err = "not reading '" + path + "': external files are not read";
  return false;
}
bool no_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "not writing files";
  return false;
}

/// Image "loader": keeps the encoded bytes as they are (the buffer view was range-checked).
bool keep_image_bytes(tinygltf::Image* image, const int, std::string* err, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
  if (size < 0 || (size > 0 && bytes == nullptr)) {
    if (err) *err += "image of " + std::to_string(size) + " bytes";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
  }
  return "type " + std::to_string(type);
}

int type_code(const std::string& name) {
  if (name == "SCALAR") return TINYGLTF_TYPE_SCALAR;
  if (name == "VEC2") return TINYGLTF_TYPE_VEC2;
  if (name == "VEC3") return TINYGLTF_TYPE_VEC3;
  if (name == "VEC4") return TINYGLTF_TYPE_VEC4;
  return -1;
}

/// KHR_draco_mesh_compression's {bufferView, attributes: {POSITION}}; a message when malformed.
void read_draco_extension(const tinygltf::Value& ext, Primitive& p) {
  const auto int_member = [](const tinygltf::Value& o, const char* key, int& out) {
    if (!o.IsObject() || !o.Has(key) || !o.Get(key).IsInt()) return false;
    out = o.Get(key).GetNumberAsInt();
    return true;
  };
  DracoExtension d;
  if (!int_member(ext, "bufferView", d.buffer_view)) {
    p.draco_error = "KHR_draco_mesh_compression has no integer bufferView";
  } else if (!ext.Has("attributes") ||
             !int_member(ext.Get("attributes"), "POSITION", d.position_id)) {
    p.draco_error = "KHR_draco_mesh_compression has no integer attributes.POSITION";
  } else {
    const tinygltf::Value& a = ext.Get("attributes");
    int_member(a, "TEXCOORD_0", d.texcoord0_id);
    int_member(a, "NORMAL", d.normal_id);
    int_member(a, "COLOR_0", d.color0_id);
  }
  p.draco = d;
}

Document convert(tinygltf::Model& m) {
  Document doc;
  for (auto& b : m.buffers) doc.buffers.push_back(std::move(b.data));
  for (const auto& v : m.bufferViews) {
    doc.buffer_views.push_back({v.buffer, v.byteOffset, v.byteLength, v.byteStride, v.target});
    const auto b = static_cast<size_t>(v.buffer);  // check_resources checked the range
    if (v.buffer < 0 || b >= doc.buffers.size() || v.byteOffset > doc.buffers[b].size() ||
        v.byteLength > doc.buffers[b].size() - v.byteOffset)
      fail("bufferView " + std::to_string(doc.buffer_views.size() - 1) +
           " lies outside its buffer");
  }
  for (const auto& a : m.accessors) {
    Accessor r{
        a.bufferView, a.byteOffset, a.componentType, type_name(a.type), a.normalized, a.count,
        {},           {},           std::nullopt};
    if (a.sparse.isSparse)
      r.sparse = Sparse{a.sparse.count,
                        a.sparse.indices.bufferView,
                        static_cast<uint64_t>(std::max(a.sparse.indices.byteOffset, 0)),
                        a.sparse.indices.componentType,
                        a.sparse.values.bufferView,
                        static_cast<uint64_t>(std::max(a.sparse.values.byteOffset, 0))};
    if (a.sparse.isSparse && (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0))
      r.sparse->count = -1;  // refused by the reader as a negative number
    doc.accessors.push_back(std::move(r));
  }
  for (const auto& mesh : m.meshes) {
    Mesh out;
    for (const auto& p : mesh.primitives) {
      Primitive q;
      q.mode = p.mode;
      q.indices = p.indices;
      const auto attribute = [&](const char* name) {
        const auto it = p.attributes.find(name);
        return it != p.attributes.end() ? it->second : -1;
      };
      q.position = attribute("POSITION");
      q.texcoord0 = attribute("TEXCOORD_0");
      q.normal = attribute("NORMAL");
      q.color0 = attribute("COLOR_0");
      q.material = p.material;
      if (const auto it = p.extensions.find("KHR_draco_mesh_compression"); it != p.extensions.end())
        read_draco_extension(it->second, q);
      out.primitives.push_back(std::move(q));
    }
    doc.meshes.push_back(std::move(out));
  }
  for (const auto& n : m.nodes)
    doc.nodes.push_back({n.mesh, n.children, n.matrix, n.translation, n.rotation, n.scale});
  for (const auto& s : m.scenes) doc.scenes.push_back({s.nodes});
  doc.default_scene = m.defaultScene;
  doc.extensions_required = m.extensionsRequired;
  for (auto& im : m.images) doc.images.push_back({im.mimeType, std::move(im.image)});
  return doc;
}

}  // namespace

Document parse(std::string_view bytes, bool binary) {
  if (bytes.size() > std::numeric_limits<uint32_t>::max())
    fail(std::to_string(bytes.size()) + " bytes, more than a glTF file can hold (4 GiB)");
  const std::string_view text = json_text(bytes, binary);
  std::vector<std::string> warnings;
  std::map<std::pair<size_t, size_t>, int> draco_indices;
  Document materials;
  std::string rebuilt;  // the bytes tinygltf reads instead, when its JSON had to change
  {
    Json root;
    try {
      root = Json::parse(text.begin(), text.end());
    } catch (const Json::exception& e) {
      fail(std::string(binary ? "JSON chunk: " : "JSON: ") + e.what());
    }
    if (!root.is_object()) fail("the JSON is not an object");
    JsonPath path;
    scan_json(root, path, 0, false);
    check_resources(root, binary, warnings);
    read_materials(root, materials);
    if (set_aside_draco_indices(root, draco_indices))
      rebuilt = binary ? glb_with_json(bytes, root.dump()) : root.dump();
  }
  const std::string_view input = rebuilt.empty() ? bytes : std::string_view(rebuilt);
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&no_file_exists, &no_expand, &no_read, &no_write, nullptr});
  loader.SetImageLoader(&keep_image_bytes, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    const auto size = static_cast<unsigned int>(input.size());
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                              reinterpret_cast<const unsigned char*>(input.data()),
                                              size, "", tinygltf::REQUIRE_VERSION)
                : loader.LoadASCIIFromString(&model, &err, &warn, input.data(), size, "",
                                             tinygltf::REQUIRE_VERSION);
  } catch (const std::exception& e) {
    fail(std::string("tinygltf: ") + e.what());
  }
  if (!ok) {
    const std::string first = printable(err.substr(0, err.find('\n')), 240);
    fail("tinygltf: " + (first.empty() ? std::string("cannot parse the file") : first));
  }
  std::string().swap(rebuilt);
  Document doc = convert(model);
  for (const auto& [at, indices] : draco_indices)
    if (at.first < doc.meshes.size() && at.second < doc.meshes[at.first].primitives.size())
      doc.meshes[at.first].primitives[at.second].indices = indices;
  doc.warnings = std::move(warnings);
  doc.material_json = std::move(materials.material_json);
  doc.material_names = std::move(materials.material_names);
  doc.image_mime = std::move(materials.image_mime);
  return doc;
}

std::string write_glb(const GlbContent& content) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "remesh";
  tinygltf::Buffer buffer;
  buffer.data = content.bin;
  m.buffers.push_back(std::move(buffer));
  for (const auto& v : content.buffer_views) {
    tinygltf::BufferView bv;
    bv.buffer = v.buffer;
    bv.byteOffset = v.byte_offset;
    bv.byteLength = v.byte_length;
    bv.byteStride = v.byte_stride;
    bv.target = v.target;
    m.bufferViews.push_back(std::move(bv));
  }
  for (const auto& a : content.accessors) {
    tinygltf::Accessor acc;
    acc.bufferView = a.buffer_view;
    acc.byteOffset = a.byte_offset;
    acc.componentType = a.component_type;
    acc.type = type_code(a.type);
    acc.count = a.count;
    acc.minValues = a.min;
    acc.maxValues = a.max;
    m.accessors.push_back(std::move(acc));
  }
  tinygltf::Mesh mesh;
  for (const GlbPrimitive& p : content.primitives) {
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = 0;
    for (const auto& [name, accessor] : content.attributes) prim.attributes[name] = accessor;
    prim.indices = p.indices;
    prim.material = p.material;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    mesh.primitives.push_back(std::move(prim));
  }
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.indices = 1;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  if (content.draco) {
    tinygltf::Value::Object attributes{{"POSITION", tinygltf::Value(content.draco->position_id)}};
    tinygltf::Value::Object ext{{"bufferView", tinygltf::Value(content.draco->buffer_view)},
                                {"attributes", tinygltf::Value(std::move(attributes))}};
    prim.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(std::move(ext));
    m.extensionsUsed.push_back("KHR_draco_mesh_compression");
    m.extensionsRequired.push_back("KHR_draco_mesh_compression");
  }
  if (content.primitives.empty()) mesh.primitives.push_back(std::move(prim));
  m.meshes.push_back(std::move(mesh));
  tinygltf::Node node;
  node.mesh = 0;
  m.nodes.push_back(std::move(node));
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(std::move(scene));
  m.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, out, /*prettyPrint=*/false, /*writeBinary=*/true))
    throw InvalidInput("glTF encode: tinygltf could not serialize the mesh");
  if (content.material_json.empty()) return std::move(out).str();
  // The materials, textures, samplers and images, merged into tinygltf's JSON chunk.
  const std::string glb = std::move(out).str();
  const std::string_view text = json_text(glb, true);
  Json root = Json::parse(text.begin(), text.end());
  Json materials = Json::parse(content.material_json);
  if (const auto im = materials.find("images"); im != materials.end() && im->is_array())
    for (Json& image : *im) {
      const auto view = image.is_object() ? image.find("bufferView") : image.end();
      if (view == image.end() || !view->is_number_unsigned()) continue;
      const auto i = view->get<size_t>();
      if (i < content.image_views.size() && content.image_views[i] >= 0) {
        image["bufferView"] = content.image_views[i];
        if (!content.image_mime[i].empty()) image["mimeType"] = content.image_mime[i];
      } else {
        image.erase("bufferView");  // no bytes to point at
      }
    }
  for (auto it = materials.begin(); it != materials.end(); ++it)
    if (it.key() == "extensionsUsed")
      for (const Json& e : it.value()) root["extensionsUsed"].push_back(e);
    else
      root[it.key()] = it.value();
  return glb_with_json(glb, root.dump());
}

}  // namespace remesh::io::detail::gltf
