#include "core/io/gltf_accessors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <string>

#include "core/util/errors.h"

namespace remesh::io::detail::gltf {
namespace {

int component_size(int type) {
  switch (type) {
    case kByte:
    case kUnsignedByte:
      return 1;
    case kShort:
    case kUnsignedShort:
      return 2;
    case kUnsignedInt:
    case kFloat:
      return 4;
  }
  return 0;
}

int component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

std::string component_name(int type) {
  switch (type) {
    case kByte:
      return "byte";
    case kUnsignedByte:
      return "unsigned byte";
    case kShort:
      return "short";
    case kUnsignedShort:
      return "unsigned short";
    case kUnsignedInt:
      return "unsigned int";
    case kFloat:
      return "float";
  }
  return "component type " + std::to_string(type);
}

template <class T>
double load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

/// One component at p (little-endian, as glTF and every target we build for).
double component(const unsigned char* p, int type) {
  switch (type) {
    case kByte:
      return load<int8_t>(p);
    case kUnsignedByte:
      return load<uint8_t>(p);
    case kShort:
      return load<int16_t>(p);
    case kUnsignedShort:
      return load<uint16_t>(p);
    case kUnsignedInt:
      return load<uint32_t>(p);
    case kFloat:
      return load<float>(p);
  }
  return 0;
}

/// The bytes of `count` elements of `element` bytes, `stride` apart, from byte `offset` of
/// buffer view `view` (nullptr when count is 0). `what` names the accessor for messages.
const unsigned char* view_bytes(const Document& doc, int64_t view, uint64_t offset, uint64_t count,
                                uint64_t element, uint64_t stride, const std::string& what) {
  if (view < 0 || static_cast<uint64_t>(view) >= doc.buffer_views.size())
    throw InvalidInput(what + ": bufferView " + std::to_string(view) + " does not exist (" +
                       std::to_string(doc.buffer_views.size()) + " buffer views)");
  const BufferView& v = doc.buffer_views[static_cast<size_t>(view)];
  const auto& buffer = doc.buffers.at(static_cast<size_t>(v.buffer));  // parse() checked both
  if (count == 0) return nullptr;
  // count <= byte_length first, so that the products below cannot overflow (stride <= 252).
  if (count > v.byte_length || offset > v.byte_length ||
      (count - 1) * stride + element > v.byte_length - offset)
    throw InvalidInput(what + ": " + std::to_string(count) + " elements of " +
                       std::to_string(element) + " bytes, " + std::to_string(stride) +
                       " apart, from byte " + std::to_string(offset) +
                       " do not fit in bufferView " + std::to_string(view) + " (" +
                       std::to_string(v.byte_length) + " bytes)");
  return buffer.data() + v.byte_offset + offset;
}

/// Calls put(i, bytes of element i) for each element of accessor `a` in order, then for each
/// sparse substitution (put may see an index twice); an accessor without a buffer view has
/// all-zero elements (put(i, zeros)).
template <class Put>
void for_each_element(const Document& doc, const Accessor& a, const std::string& what,
                      uint64_t& budget, Put&& put) {
  const int csize = component_size(a.component_type);
  const auto element = static_cast<uint64_t>(csize * component_count(a.type));
  if (a.count > budget)
    throw LimitExceeded(what + ": " + std::to_string(a.count) + " elements, more than the " +
                        std::to_string(budget) + " left of what this input size allows to read");
  budget -= a.count;
  if (a.buffer_view >= 0) {
    if (static_cast<size_t>(a.buffer_view) >= doc.buffer_views.size())
      throw InvalidInput(what + ": bufferView " + std::to_string(a.buffer_view) +
                         " does not exist (" + std::to_string(doc.buffer_views.size()) +
                         " buffer views)");
    const BufferView& view = doc.buffer_views[static_cast<size_t>(a.buffer_view)];
    const uint64_t stride = view.byte_stride ? view.byte_stride : element;
    if (stride < element)
      throw InvalidInput(what + ": byteStride " + std::to_string(stride) + " of bufferView " +
                         std::to_string(a.buffer_view) + " is less than its " +
                         std::to_string(element) + "-byte elements");
    const unsigned char* p =
        view_bytes(doc, a.buffer_view, a.byte_offset, a.count, element, stride, what);
    for (uint64_t i = 0; i < a.count; ++i) put(i, p + i * stride);
  } else {
    const unsigned char zeros[64] = {};
    for (uint64_t i = 0; i < a.count; ++i) put(i, zeros);
  }
  if (!a.sparse) return;
  const Sparse& s = *a.sparse;
  const std::string sw = what + " sparse";
  if (s.count < 1 || static_cast<uint64_t>(s.count) > a.count)
    throw InvalidInput(sw + ": count " + std::to_string(s.count) + ", need 1 .. " +
                       std::to_string(a.count) + " (the accessor's count)");
  const int isize = component_size(s.indices_type);
  if (s.indices_type != kUnsignedByte && s.indices_type != kUnsignedShort &&
      s.indices_type != kUnsignedInt)
    throw InvalidInput(sw + ": indices of " + component_name(s.indices_type) +
                       ", need unsigned byte, short or int");
  const auto n = static_cast<uint64_t>(s.count);
  const unsigned char* idx =
      view_bytes(doc, s.indices_view, s.indices_offset, n, static_cast<uint64_t>(isize),
                 static_cast<uint64_t>(isize), sw + " indices");
  const unsigned char* val =
      view_bytes(doc, s.values_view, s.values_offset, n, element, element, sw + " values");
  for (uint64_t k = 0; k < n; ++k) {
    const auto i =
        static_cast<uint64_t>(component(idx + k * static_cast<uint64_t>(isize), s.indices_type));
    if (i >= a.count)
      throw InvalidInput(sw + ": index " + std::to_string(i) + " (entry " + std::to_string(k) +
                         ") is past the accessor's " + std::to_string(a.count) + " elements");
    put(i, val + k * element);
  }
}

/// The accessor, checked to be of `type` with one of `allowed` component types.
const Accessor& typed_accessor(const Document& doc, int index, const std::string& where,
                               const char* type, std::initializer_list<int> allowed,
                               std::string& what) {
  const Accessor& a = accessor_at(doc, index, where);
  what = where + " accessor " + std::to_string(index);
  if (a.type != type) throw InvalidInput(what + " is " + a.type + ", need " + type);
  if (std::find(allowed.begin(), allowed.end(), a.component_type) == allowed.end()) {
    std::string names;
    for (int t : allowed) names += (names.empty() ? "" : ", ") + component_name(t);
    throw InvalidInput(what + " has " + component_name(a.component_type) + " components, need " +
                       names);
  }
  return a;
}

}  // namespace

const Accessor& accessor_at(const Document& doc, int index, const std::string& where) {
  if (index < 0 || static_cast<size_t>(index) >= doc.accessors.size())
    throw InvalidInput(where + ": accessor " + std::to_string(index) + " does not exist (" +
                       std::to_string(doc.accessors.size()) + " accessors)");
  return doc.accessors[static_cast<size_t>(index)];
}

double dequantize(double c, int component_type, bool normalized) {
  if (!normalized) return c;
  switch (component_type) {
    case kByte:
      return std::max(c / 127.0, -1.0);
    case kUnsignedByte:
      return c / 255.0;
    case kShort:
      return std::max(c / 32767.0, -1.0);
    case kUnsignedShort:
      return c / 65535.0;
  }
  return c;
}

std::vector<double> read_attribute(const Document& doc, int index, const std::string& where,
                                   int components, uint64_t& budget) {
  static const char* const types[] = {"SCALAR", "VEC2", "VEC3", "VEC4"};
  std::string what;
  const Accessor& a =
      typed_accessor(doc, index, where, types[std::clamp(components, 1, 4) - 1],
                     {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort}, what);
  if (a.normalized && a.component_type == kFloat)
    throw InvalidInput(what + ": float components cannot be normalized");
  std::vector<double> out;
  const int ct = a.component_type;
  const int csize = component_size(ct);
  const auto n = static_cast<size_t>(components);
  for_each_element(doc, a, what, budget, [&](uint64_t i, const unsigned char* p) {
    if (out.empty()) out.resize(static_cast<size_t>(a.count) * n);
    for (size_t k = 0; k < n; ++k)
      out[static_cast<size_t>(i) * n + k] =
          dequantize(component(p + static_cast<int>(k) * csize, ct), ct, a.normalized);
  });
  for (size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw InvalidInput(what + ": element " + std::to_string(i / n) +
                         " has a non-finite coordinate");
  return out;
}

std::vector<Vec3> read_positions(const Document& doc, int index, const std::string& where,
                                 uint64_t& budget) {
  const std::vector<double> x = read_attribute(doc, index, where, 3, budget);
  std::vector<Vec3> out(x.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  return out;
}

std::vector<uint32_t> read_indices(const Document& doc, int index, const std::string& where,
                                   uint64_t& budget) {
  std::string what;
  const Accessor& a = typed_accessor(doc, index, where + " indices", "SCALAR",
                                     {kUnsignedByte, kUnsignedShort, kUnsignedInt}, what);
  if (a.normalized) throw InvalidInput(what + ": indices cannot be normalized");
  std::vector<uint32_t> out;
  const int ct = a.component_type;
  for_each_element(doc, a, what, budget, [&](uint64_t i, const unsigned char* p) {
    if (out.empty()) out.resize(static_cast<size_t>(a.count));
    out[static_cast<size_t>(i)] = static_cast<uint32_t>(component(p, ct));
  });
  return out;
}

}  // namespace remesh::io::detail::gltf
