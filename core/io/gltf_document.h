#pragma once
/// @file gltf_document.h
/// Internal to core/io: a glTF 2.0 asset as the mesh reader needs it, in plain structs, and
/// what the GLB writer serializes. gltf_tinygltf.cpp is the one translation unit that sees
/// tinygltf and its JSON library (both compiled there with hidden visibility): libdraco carries
/// its own, older build of tinygltf whose tinygltf::Model has another layout, so no tinygltf
/// type may cross into other files, and no call may bind to the other copy.
///
/// Indices are as in the file (-1 = absent); nothing here is range-checked except what
/// parse() documents: gltf_accessors.cpp, gltf_scene.cpp and gltf_format.cpp check the rest
/// and name the element in their messages.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace remesh::io::detail::gltf {

/// Accessor component types (the glTF enums).
enum ComponentType : int {
  kByte = 5120,
  kUnsignedByte = 5121,
  kShort = 5122,
  kUnsignedShort = 5123,
  kUnsignedInt = 5125,
  kFloat = 5126,
};

/// Primitive modes.
enum Mode : int {
  kPoints = 0,
  kLines,
  kLineLoop,
  kLineStrip,
  kTriangles,
  kTriangleStrip,
  kTriangleFan
};

struct BufferView {
  int buffer = -1;
  uint64_t byte_offset = 0;
  uint64_t byte_length = 0;
  uint64_t byte_stride = 0;  ///< 0 = tightly packed
  int target = 0;            ///< 34962 vertex data, 34963 indices, 0 = unspecified
};

struct Sparse {
  int64_t count = 0;
  int indices_view = -1;
  uint64_t indices_offset = 0;
  int indices_type = 0;  ///< kUnsignedByte, kUnsignedShort or kUnsignedInt
  int values_view = -1;
  uint64_t values_offset = 0;
};

struct Accessor {
  int buffer_view = -1;  ///< -1: every element is zero (before `sparse`)
  uint64_t byte_offset = 0;
  int component_type = 0;
  std::string type;  ///< "SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"
  bool normalized = false;
  uint64_t count = 0;
  std::vector<double> min, max;  ///< written by write_glb; the reader ignores them
  std::optional<Sparse> sparse;
};

/// KHR_draco_mesh_compression on a primitive: the compressed bytes and the Draco attribute id
/// that holds POSITION.
struct DracoExtension {
  int buffer_view = -1;
  int position_id = -1;
  int texcoord0_id = -1;  ///< the Draco attribute ids of TEXCOORD_0, NORMAL, COLOR_0 (-1 = none)
  int normal_id = -1;
  int color0_id = -1;
};

struct Primitive {
  int mode = kTriangles;
  int position = -1;  ///< accessor of the POSITION attribute
  int indices = -1;   ///< accessor of the indices; -1 = not indexed
  int texcoord0 = -1;  ///< accessors of TEXCOORD_0, NORMAL and COLOR_0 (-1 = absent)
  int normal = -1;
  int color0 = -1;
  int material = -1;  ///< the primitive's material (-1 = none)
  std::optional<DracoExtension> draco;
  /// What parse() found wrong with the extension object (empty: nothing); the reader refuses
  /// the primitive with it, if it reads it.
  std::string draco_error;
};

struct Mesh {
  std::vector<Primitive> primitives;
};

struct Node {
  int mesh = -1;
  std::vector<int> children;
  std::vector<double> matrix;       ///< 16 numbers, column-major, or empty
  std::vector<double> translation;  ///< 3 or empty
  std::vector<double> rotation;     ///< quaternion x y z w, or empty
  std::vector<double> scale;        ///< 3 or empty
};

struct Scene {
  std::vector<int> nodes;
};

/// An image as stored in the file (not decoded): the bytes of its buffer view or data: URI.
struct Image {
  std::string mime_type;
  std::vector<unsigned char> bytes;
};

struct Document {
  std::vector<std::vector<unsigned char>> buffers;  ///< each exactly its byteLength long
  std::vector<BufferView> buffer_views;             ///< each inside its buffer (parse checks)
  std::vector<Accessor> accessors;
  std::vector<Mesh> meshes;
  std::vector<Node> nodes;
  std::vector<Scene> scenes;
  int default_scene = -1;  ///< the `scene` property
  std::vector<std::string> extensions_required;
  std::vector<Image> images;
  std::vector<std::string> warnings;  ///< for DecodeReport::warnings
  /// The file's "materials", "textures", "samplers" and "images" arrays (those it has) as one
  /// JSON object, each image's bufferView or data: URI replaced by "bufferView": its own index
  /// (into `images`, whose bytes it is; an external image keeps its uri and has no bytes);
  /// "" when the file has none of them. As MaterialLibrary::gltf_json documents.
  std::string material_json;
  std::vector<std::string> material_names;  ///< each material's name ("" when unnamed)
  std::vector<std::string> image_mime;      ///< each image's mimeType (or its data: URI's)
};

/// Parses a binary glTF (.glb, whose 12-byte header the caller has checked) or a JSON glTF
/// (.gltf) whose buffers and images are embedded (data: URIs; a GLB's first buffer may be its
/// BIN chunk). Checks before tinygltf sees the JSON: nesting depth, integers tinygltf would
/// truncate, every buffer view inside its buffer, and no buffer in an external file (a job is
/// the bytes of one file, and tinygltf is given no file system). External images are skipped
/// with a warning.
/// @throws InvalidInput ("glTF: ..." saying what and where).
Document parse(std::string_view bytes, bool binary);

/// Serializes one mesh as a binary glTF: `bin` is the BIN chunk (the single buffer), one node
/// and scene, one primitive (TRIANGLES) with POSITION = accessors[0] and indices =
/// accessors[1]; with `draco`, the primitive carries KHR_draco_mesh_compression (declared
/// used and required) and the accessors have no buffer view.
///
/// With `primitives` (plain meshes only): one primitive each (indices accessor, material or
/// -1), all with the vertex attributes `attributes` (name, accessor) besides POSITION = 0;
/// `material_json` (as Document::material_json: "materials", "textures", "samplers", "images"
/// and "extensionsUsed") is merged into the document, each image's bufferView given by
/// image_views.
struct GlbPrimitive {
  int indices = 1;
  int material = -1;
};
struct GlbContent {
  std::vector<unsigned char> bin;
  std::vector<BufferView> buffer_views;
  std::vector<Accessor> accessors;
  std::optional<DracoExtension> draco;
  std::vector<std::pair<std::string, int>> attributes;
  std::vector<GlbPrimitive> primitives;
  std::string material_json;
  /// Image i's buffer view (its "bufferView" in material_json is i; -1 = no bytes, the image
  /// is written as material_json has it) and mimeType ("" = as material_json has it).
  std::vector<int> image_views;
  std::vector<std::string> image_mime;
};
std::string write_glb(const GlbContent& content);

}  // namespace remesh::io::detail::gltf
