#pragma once
/// @file position_key.h
/// A key of a position's exact coordinates, for hash maps that find equal positions: two keys
/// are equal when their coordinates compare equal (so -0 == +0; a NaN equals nothing), and
/// equal keys hash alike (the hash reads the bits of the coordinates with -0 stored as +0).

#include <bit>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <tuple>

#include "core/mesh/tri_mesh.h"

namespace remesh {

/// Mixes `value` into the hash `seed` (the boost::hash_combine step).
inline void hash_combine(size_t& seed, size_t value) {
  seed ^= value + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
}

struct PositionKey {
  double x = 0, y = 0, z = 0;  // -0 stored as +0

  PositionKey() = default;
  explicit PositionKey(const Vec3& p)
      : x(plus_zero(p.x())), y(plus_zero(p.y())), z(plus_zero(p.z())) {}

  bool operator==(const PositionKey&) const = default;
  /// Lexicographic by x, y, z (a strict weak order on finite coordinates).
  bool operator<(const PositionKey& o) const { return std::tie(x, y, z) < std::tie(o.x, o.y, o.z); }

 private:
  static double plus_zero(double d) { return d == 0 ? 0.0 : d; }
};

struct PositionKeyHash {
  size_t operator()(const PositionKey& k) const {
    size_t h = 0;
    for (double d : {k.x, k.y, k.z})
      hash_combine(h, std::hash<uint64_t>{}(std::bit_cast<uint64_t>(d)));
    return h;
  }
};

}  // namespace remesh
