// Binary glTF 2.0 (.glb) through libdraco's glTF support (tinygltf inside): one mesh, positions
// only, with KHR_draco_mesh_compression or plain accessors.
#include <draco/compression/draco_compression_options.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/io/gltf_decoder.h>
#include <draco/io/gltf_encoder.h>

#include <cstdint>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/draco_mesh.h"
#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

uint32_t le32(std::string_view s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);  // glTF is little-endian, as is every target we build for
  return v;
}

/// The 12-byte GLB header: magic "glTF", version 2, total length = the input's size.
void check_glb_header(std::string_view bytes) {
  if (bytes.empty()) throw InvalidInput("glTF: empty input");
  if (bytes.size() < 20)
    throw InvalidInput("glTF: " + std::to_string(bytes.size()) +
                       " bytes, too short for a binary glTF (.glb) header");
  if (bytes.substr(0, 4) != "glTF")
    throw InvalidInput(
        "glTF: not a binary glTF file (no 'glTF' magic; JSON .gltf files are not supported, "
        "convert them to .glb)");
  const uint32_t version = le32(bytes, 4), length = le32(bytes, 8);
  if (version != 2)
    throw InvalidInput("glTF: container version " + std::to_string(version) + ", need 2");
  if (length != bytes.size())
    throw InvalidInput("glTF: header says " + std::to_string(length) + " bytes, the file has " +
                       std::to_string(bytes.size()) + " (truncated?)");
}

/// A JSON value, enough of one for the glTF checks below.
struct Json {
  enum Kind { null, boolean, number, string, array, object } kind = null;
  double num = 0;
  std::string str;
  struct Field;
  std::vector<Json> items;    // array
  std::vector<Field> fields;  // object (a pair<string, Json> would need Json complete)
  const Json* get(std::string_view key) const;
  const Json* at(double index) const {
    if (kind != array || !(index >= 0) || index >= static_cast<double>(items.size()) ||
        index != std::floor(index))
      return nullptr;
    return &items[static_cast<size_t>(index)];
  }
  double number_or(std::string_view key, double fallback) const {
    const Json* v = get(key);
    return v && v->kind == number ? v->num : fallback;
  }
};

struct Json::Field {
  std::string key;
  Json value;
};

const Json* Json::get(std::string_view key) const {
  for (const Field& f : fields)
    if (f.key == key) return &f.value;
  return nullptr;
}

/// A strict recursive-descent JSON reader (depth-limited); @throws InvalidInput.
class JsonReader {
 public:
  explicit JsonReader(std::string_view s) : s_(s) {}
  Json parse() {
    Json v = value(0);
    ws();
    if (pos_ != s_.size()) fail("text after the value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput("glTF: JSON chunk, byte " + std::to_string(pos_) + ": " + what);
  }
  void ws() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\r' || s_[pos_] == '\t'))
      ++pos_;
  }
  bool eat(char c) {
    ws();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  std::string text() {
    if (!eat('"')) fail("expected a string");
    std::string r;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\') {
        if (++pos_ >= s_.size()) break;
        if (s_[pos_] == 'u') pos_ += 4;  // kept as is: keys and names only need ASCII
        else r += s_[pos_];
        ++pos_;
      } else {
        r += s_[pos_++];
      }
    }
    if (pos_ >= s_.size()) fail("unterminated string");
    ++pos_;
    return r;
  }
  Json value(int depth) {
    if (depth > 64) fail("nested too deeply");
    ws();
    if (pos_ >= s_.size()) fail("unexpected end");
    Json v;
    const char c = s_[pos_];
    if (c == '{') {
      ++pos_;
      v.kind = Json::object;
      if (eat('}')) return v;
      do {
        std::string k = text();
        if (!eat(':')) fail("expected ':'");
        v.fields.push_back({std::move(k), value(depth + 1)});
      } while (eat(','));
      if (!eat('}')) fail("expected '}'");
    } else if (c == '[') {
      ++pos_;
      v.kind = Json::array;
      if (eat(']')) return v;
      do v.items.push_back(value(depth + 1));
      while (eat(','));
      if (!eat(']')) fail("expected ']'");
    } else if (c == '"') {
      v.kind = Json::string;
      v.str = text();
    } else if (s_.substr(pos_, 4) == "true" || s_.substr(pos_, 4) == "null") {
      v.kind = s_[pos_] == 't' ? Json::boolean : Json::null;
      pos_ += 4;
    } else if (s_.substr(pos_, 5) == "false") {
      v.kind = Json::boolean;
      pos_ += 5;
    } else {
      const char* begin = s_.data() + pos_;
      char* end = nullptr;
      const std::string tmp(begin, std::min<size_t>(s_.size() - pos_, 64));
      v.num = std::strtod(tmp.c_str(), &end);
      const size_t used = static_cast<size_t>(end - tmp.c_str());
      if (used == 0) fail("unexpected character");
      v.kind = Json::number;
      pos_ += used;
    }
    return v;
  }
  std::string_view s_;
  size_t pos_ = 0;
};

/// libdraco's glTF decoder trusts the index values of plain (not Draco-compressed) primitives:
/// an index past the POSITION accessor made it read beyond the attribute's buffer (found by
/// hostile_test's mutations under ASan). So every plain primitive's index accessor is read here
/// first and each index checked against the POSITION count, after its byte range is checked
/// against its buffer view and the binary chunk.
void check_plain_primitives(std::string_view bytes) {
  // Chunks: JSON first, then an optional BIN.
  const uint32_t json_len = le32(bytes, 12), json_type = le32(bytes, 16);
  if (json_type != 0x4E4F534Au || json_len > bytes.size() - 20)
    throw InvalidInput("glTF: the first chunk is not a JSON chunk that fits in the file");
  const Json gltf = JsonReader(bytes.substr(20, json_len)).parse();
  std::string_view bin;
  const size_t bin_at = 20 + size_t{json_len};
  if (bin_at + 8 <= bytes.size() && le32(bytes, bin_at + 4) == 0x004E4942u) {
    const uint32_t n = le32(bytes, bin_at);
    if (n > bytes.size() - bin_at - 8) throw InvalidInput("glTF: the BIN chunk is truncated");
    bin = bytes.substr(bin_at + 8, n);
  }
  const Json* meshes = gltf.get("meshes");
  const Json* accessors = gltf.get("accessors");
  const Json* views = gltf.get("bufferViews");
  if (!meshes || meshes->kind != Json::array) return;  // no mesh: the decoder says so
  for (size_t mi = 0; mi < meshes->items.size(); ++mi) {
    const Json* prims = meshes->items[mi].get("primitives");
    if (!prims || prims->kind != Json::array) continue;
    for (size_t pi = 0; pi < prims->items.size(); ++pi) {
      const Json& prim = prims->items[pi];
      const std::string where = "glTF: mesh " + std::to_string(mi) + " primitive " + std::to_string(pi);
      const Json* ext = prim.get("extensions");
      if (ext && ext->get("KHR_draco_mesh_compression")) continue;  // Draco's decoder checks
      const Json* attrs = prim.get("attributes");
      const Json* pos_id = attrs ? attrs->get("POSITION") : nullptr;
      const Json* pos = pos_id && accessors ? accessors->at(pos_id->num) : nullptr;
      if (!pos) throw InvalidInput(where + ": no valid POSITION accessor");
      const double n_points = pos->number_or("count", -1);
      {  // the positions themselves: float VEC3 inside their view and the BIN chunk
        const Json* view = views ? views->at(pos->number_or("bufferView", -1)) : nullptr;
        const Json* type = pos->get("type");
        if (!view || !(n_points >= 0) || pos->number_or("componentType", 0) != 5126 || !type ||
            type->str != "VEC3")
          throw InvalidInput(where + ": POSITION must be a float VEC3 accessor with a buffer view");
        const double stride = view->number_or("byteStride", 12);
        const double start = view->number_or("byteOffset", 0) + pos->number_or("byteOffset", 0);
        const double view_end = view->number_or("byteOffset", 0) + view->number_or("byteLength", -1);
        if (view->number_or("buffer", 0) != 0 || !(stride >= 12) || !(start >= 0) ||
            (n_points > 0 && (start + (n_points - 1) * stride + 12 > view_end ||
                              view_end > static_cast<double>(bin.size()))))
          throw InvalidInput(where + ": the positions lie outside their buffer view or the BIN chunk");
      }
      const Json* idx_id = prim.get("indices");
      if (!idx_id) continue;
      const Json* idx = accessors ? accessors->at(idx_id->num) : nullptr;
      if (!idx) throw InvalidInput(where + ": indices name no accessor");
      const double count = idx->number_or("count", -1);
      const int type = static_cast<int>(idx->number_or("componentType", 0));
      const size_t size = type == 5121 ? 1 : type == 5123 ? 2 : type == 5125 ? 4 : 0;
      const Json* view = views ? views->at(idx->number_or("bufferView", -1)) : nullptr;
      if (!size || !view || !(count >= 0) || !(n_points >= 0))
        throw InvalidInput(where + ": indices accessor without a valid count, type or buffer view");
      const double stride = view->number_or("byteStride", static_cast<double>(size));
      const double start = view->number_or("byteOffset", 0) + idx->number_or("byteOffset", 0);
      const double view_end = view->number_or("byteOffset", 0) + view->number_or("byteLength", -1);
      const double last = start + (count - 1) * stride + static_cast<double>(size);
      if (view->number_or("buffer", 0) != 0 || !(stride >= static_cast<double>(size)) ||
          !(start >= 0) || (count > 0 && (last > view_end || view_end > static_cast<double>(bin.size()))))
        throw InvalidInput(where + ": the indices lie outside their buffer view or the BIN chunk");
      for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
        const size_t at = static_cast<size_t>(start) + i * static_cast<size_t>(stride);
        uint32_t v = 0;
        std::memcpy(&v, bin.data() + at, size);  // little-endian, zero-extended
        if (v >= n_points)
          throw InvalidInput(where + ": index " + std::to_string(i) + " is " + std::to_string(v) +
                             ", past the " + std::to_string(static_cast<uint64_t>(n_points)) +
                             " positions");
      }
    }
  }
}

}  // namespace

TriMesh decode_glb(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  check_glb_header(bytes);
  check_plain_primitives(bytes);
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  draco::GltfDecoder decoder;
  auto decoded = decoder.DecodeFromBuffer(&buffer);
  if (!decoded.ok()) throw InvalidInput("glTF: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
  // The decoder joins all primitives and applies the node transforms; points split by
  // normals or texture seams share a position value and so one vertex.
  return from_draco_mesh(*dm, options, report, "glTF");
}

std::string encode_glb(const TriMesh& mesh, const EncodeOptions& options) {
  check_draco_options(options);
  const std::unique_ptr<draco::Mesh> dm = to_draco_mesh(mesh, "glTF encode");
  if (options.glb_draco) {
    draco::DracoCompressionOptions compression;
    compression.compression_level = options.draco_compression_level;
    compression.quantization_position.SetQuantizationBits(options.draco_quantization_bits);
    dm->SetCompressionEnabled(true);
    dm->SetCompressionOptions(compression);
  }
  draco::GltfEncoder encoder;
  draco::EncoderBuffer out;
  const draco::Status status = encoder.EncodeToBuffer(*dm, &out);
  if (!status.ok()) throw InvalidInput("glTF encode: " + status.error_msg_string());
  return std::string(out.data(), out.size());
}

}  // namespace remesh::io::detail
