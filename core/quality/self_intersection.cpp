#include "core/quality/self_intersection.h"

#include <algorithm>

#include "core/quality/predicates.h"

namespace remesh::quality {
namespace {

using predicates::orient2d;
using predicates::orient2d_projected;
using predicates::kUnsettled;
using predicates::orient3d;
using predicates::orient3d_filtered;
using Tri = std::array<Vec3, 3>;

// ---- In a coordinate plane (a projection dropping one axis) ----

struct Point2 {
  double x, y;
};
using Tri2 = std::array<Point2, 3>;

Point2 project(const Vec3& p, int axis) { return {p[(axis + 1) % 3], p[(axis + 2) % 3]}; }

int orient(const Point2& a, const Point2& b, const Point2& c) {
  return orient2d(a.x, a.y, b.x, b.y, c.x, c.y);
}

// Whether p, collinear with a and b, lies on the segment [a, b]: whether it lies in its box.
bool in_box(const Point2& a, const Point2& b, const Point2& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Whether the closed segments [p, q] and [r, s] meet (either may be a point).
bool segments_meet_2d(const Point2& p, const Point2& q, const Point2& r, const Point2& s) {
  const int d1 = orient(r, s, p), d2 = orient(r, s, q);
  const int d3 = orient(p, q, r), d4 = orient(p, q, s);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && in_box(r, s, p)) || (d2 == 0 && in_box(r, s, q)) ||
         (d3 == 0 && in_box(p, q, r)) || (d4 == 0 && in_box(p, q, s));
}

// Whether x lies in the convex hull of t (a triangle, segment or point).
bool in_hull_2d(const Point2& x, const Tri2& t) {
  const int o = orient(t[0], t[1], t[2]);
  if (o == 0) {  // a flat t is the union of its edges
    for (int i = 0; i < 3; ++i)
      if (segments_meet_2d(x, x, t[i], t[(i + 1) % 3])) return true;
    return false;
  }
  for (int i = 0; i < 3; ++i)
    if (orient(t[i], t[(i + 1) % 3], x) == -o) return false;
  return true;
}

// Whether the line through an edge of t has t (or, for a flat t on that line, nothing) on one
// side and every point of o strictly on the other: a sufficient, exact test that the hulls
// are apart, which settles most disjoint pairs with a few orientations.
bool edge_line_separates(const Tri2& t, const Tri2& o) {
  for (int i = 0; i < 3; ++i) {
    const Point2 &p = t[i], &q = t[(i + 1) % 3];
    if (p.x == q.x && p.y == q.y) continue;
    const int s = orient(p, q, t[(i + 2) % 3]);
    const int s0 = orient(p, q, o[0]);
    if (s0 == 0 || s0 == s) continue;
    if (orient(p, q, o[1]) == s0 && orient(p, q, o[2]) == s0) return true;
  }
  return false;
}

// Whether the convex hulls of a and b meet: two convex sets meet exactly when their
// boundaries cross or one holds a point of the other.
bool hulls_meet_2d(const Tri2& a, const Tri2& b) {
  if (edge_line_separates(a, b) || edge_line_separates(b, a)) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3])) return true;
  return in_hull_2d(a[0], b) || in_hull_2d(b[0], a);
}

// ---- In space ----

// Whether the convex hulls of two point sets lying in one common plane meet. An axis
// projection whose normal component is not 0 maps the plane one-to-one, and a proper triangle
// of the plane projects to a proper triangle exactly along such an axis: then that one
// projection decides. Without a proper triangle (two segments or points): disjoint compact
// convex sets of a plane are separated by a line of it, and some axis projection maps the
// plane one-to-one, so the hulls meet exactly when they meet in all three projections.
bool coplanar_hulls_meet(const Tri& a, const Tri& b) {
  for (const Tri* t : {&a, &b})
    for (int axis = 0; axis < 3; ++axis)
      if (orient2d_projected((*t)[0], (*t)[1], (*t)[2], axis) != 0) {
        const Tri2 pa{project(a[0], axis), project(a[1], axis), project(a[2], axis)};
        const Tri2 pb{project(b[0], axis), project(b[1], axis), project(b[2], axis)};
        return hulls_meet_2d(pa, pb);
      }
  for (int axis = 0; axis < 3; ++axis) {
    const Tri2 pa{project(a[0], axis), project(a[1], axis), project(a[2], axis)};
    const Tri2 pb{project(b[0], axis), project(b[1], axis), project(b[2], axis)};
    if (!hulls_meet_2d(pa, pb)) return false;
  }
  return true;
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  return orient2d_projected(a, b, c, 0) == 0 && orient2d_projected(a, b, c, 1) == 0 &&
         orient2d_projected(a, b, c, 2) == 0;
}

bool flat(const Tri& t) { return collinear(t[0], t[1], t[2]); }

// Whether p lies on the closed segment [a, b].
bool on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  for (int k = 0; k < 3; ++k)
    if (p[k] < std::min(a[k], b[k]) || p[k] > std::max(a[k], b[k])) return false;
  return collinear(a, b, p);
}

bool boxes_meet(const Tri& a, const Tri& b) {
  for (int k = 0; k < 3; ++k) {
    const double alo = std::min({a[0][k], a[1][k], a[2][k]}), ahi = std::max({a[0][k], a[1][k], a[2][k]});
    const double blo = std::min({b[0][k], b[1][k], b[2][k]}), bhi = std::max({b[0][k], b[1][k], b[2][k]});
    if (ahi < blo || bhi < alo) return false;
  }
  return true;
}

// Whether the closed segments [p, q] and [r, s] meet.
bool segments_meet(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  if (orient3d(p, q, r, s) != 0) return false;
  return coplanar_hulls_meet(Tri{p, q, q}, Tri{r, s, s});
}

// Whether the closed segment [p, q] (p == q: a point) meets the convex hull of t, given the
// sides of t's plane that p and q lie on (sp, sq: orient3d(t[0], t[1], t[2], p or q)).
bool segment_meets_hull(const Vec3& p, const Vec3& q, const Tri& t, int sp, int sq) {
  if (sp * sq > 0) return false;
  if (sp != 0 || sq != 0) {
    // t is a proper triangle and the segment meets its plane in one point: that point lies
    // in t exactly when the line pq passes no edge of t on the wrong side (Pluecker signs).
    const int o1 = orient3d(p, q, t[0], t[1]), o2 = orient3d(p, q, t[1], t[2]),
              o3 = orient3d(p, q, t[2], t[0]);
    return !((o1 > 0 || o2 > 0 || o3 > 0) && (o1 < 0 || o2 < 0 || o3 < 0));
  }
  if (!flat(t)) return coplanar_hulls_meet(Tri{p, q, q}, t);
  for (int i = 0; i < 3; ++i)  // a flat t is the union of its edges
    if (segments_meet(p, q, t[i], t[(i + 1) % 3])) return true;
  return false;
}

// Whether the closed segment [p, q] (p == q: a point) meets the convex hull of t.
bool segment_meets_hull(const Vec3& p, const Vec3& q, const Tri& t) {
  return segment_meets_hull(p, q, t, orient3d(t[0], t[1], t[2], p), orient3d(t[0], t[1], t[2], q));
}

bool all_same_strict_sign(const int s[3]) {
  return (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0);
}

// Whether the closed convex hulls of a and b meet (each a triangle, a segment or a point).
// Two hulls that are not coplanar meet exactly when an edge of one meets the other: their
// intersection lies on the line common to both planes, where it is bounded by points of the
// triangles' boundaries (a flat hull is the union of its edges anyway).
bool hulls_meet(const Tri& a, const Tri& b) {
  if (!boxes_meet(a, b)) return false;
  int sa[3], sb[3];
  for (int i = 0; i < 3; ++i) sa[i] = orient3d(a[0], a[1], a[2], b[i]);
  if (all_same_strict_sign(sa)) return false;
  for (int i = 0; i < 3; ++i) sb[i] = orient3d(b[0], b[1], b[2], a[i]);
  if (all_same_strict_sign(sb)) return false;
  const bool a_in_plane = sb[0] == 0 && sb[1] == 0 && sb[2] == 0;
  const bool b_in_plane = sa[0] == 0 && sa[1] == 0 && sa[2] == 0;
  // A flat hull gives every sign 0: a nonzero sign in sa (sb) makes a (b) a proper triangle.
  const bool a_flat = b_in_plane && flat(a);
  const bool b_flat = a_in_plane && flat(b);
  if ((b_in_plane && !a_flat) || (a_in_plane && !b_flat)) return coplanar_hulls_meet(a, b);
  if (a_flat || !b_flat)
    for (int i = 0; i < 3; ++i)
      if (segment_meets_hull(a[i], a[(i + 1) % 3], b)) return true;
  if (!a_flat)
    for (int i = 0; i < 3; ++i)
      if (segment_meets_hull(b[i], b[(i + 1) % 3], a)) return true;
  return false;
}

// Whether the segment [a, b] has a point other than v = f[0] in the hull of f. The hull of
// (v, x, y) is the union of the segments from v to [x, y]; so two hulls holding v share a
// point other than v exactly when the far side of one shares such a point with the other
// (of two points on one ray from v, the nearer lies in both hulls).
// `sides`, when given: orient3d(f[0], f[1], f[2], a and b), already known.
bool segment_meets_beyond(const Vec3& a, const Vec3& b, const Tri& f, const int* sides = nullptr) {
  const Vec3& v = f[0];
  if (!on_segment(v, a, b))
    return sides ? segment_meets_hull(a, b, f, sides[0], sides[1]) : segment_meets_hull(a, b, f);
  // v on [a, b] (a degenerate face): split [a, b] at v into [v, a] and [v, b].
  for (const Vec3* x : {&a, &b}) {
    if (*x == v) continue;
    if (segment_meets_hull(*x, *x, f)) return true;
    if (segment_meets_beyond(f[1], f[2], Tri{v, *x, *x})) return true;
  }
  return false;
}

// Whether a plane through v settles, from double evaluations alone, that a = (v, a1, a2) and
// b = (v, b1, b2) meet at most at v: one triangle on a closed side of it and the other, but
// v, strictly on the other side. The planes tried hold v, one of a1, a2, b1, b2 and the point
// z a face size from v along the faces' mean unit normal. Around a vertex whose faces are
// nearly coplanar (a lat-long pole: hundreds of slivers), the faces' own planes leave their
// orientations to exact arithmetic; these planes cross the fan steeply. Only signs that
// orient3d_filtered settles are used (z is just some point: any plane through v would do),
// so true is exact; false says nothing.
bool apart_through_vertex(const Vec3& v, const Vec3& a1, const Vec3& a2, const Vec3& b1, const Vec3& b2) {
  const Vec3 na = (a1 - v).cross(a2 - v), nb = (b1 - v).cross(b2 - v);
  const double la = na.norm(), lb = nb.norm();
  if (!(la > 0) || !(lb > 0)) return false;
  const double size = std::max({(a1 - v).norm(), (a2 - v).norm(), (b1 - v).norm(), (b2 - v).norm()});
  const Vec3 z = v + size * (na / la + nb / lb);
  if (!z.allFinite()) return false;
  const Vec3* p[4] = {&a1, &a2, &b1, &b2};
  for (int k = 0; k < 4; ++k) {
    int side[4];
    bool settled = true;
    for (int i = 0; i < 4 && settled; ++i) {
      side[i] = i == k ? 0 : orient3d_filtered(v, *p[k], z, *p[i]);
      settled = side[i] != kUnsettled;
    }
    if (!settled) continue;
    // p[k]'s triangle on the closed side (p[k] on the plane), the other one strictly beyond.
    const int own = k < 2 ? 0 : 2, other = 2 - own;
    const int beyond = side[other], rest = side[k == own ? own + 1 : own];
    if (beyond != 0 && side[other + 1] == beyond && rest != beyond) return true;
  }
  return false;
}

// The same across a shared edge: a = (u, w, x), b = (u, w, y), u != w. A plane through u, w
// and a point off both faces along the difference of their unit normals (as given, an unfolded
// pair's normals point apart), with x and y settled strictly on opposite sides, leaves them
// only the segment [u, w] in common.
bool apart_across_edge(const Vec3& u, const Vec3& w, const Vec3& x, const Vec3& y) {
  const Vec3 na = (w - u).cross(x - u), nb = (w - u).cross(y - u);
  const double la = na.norm(), lb = nb.norm();
  if (!(la > 0) || !(lb > 0)) return false;
  const Vec3 z = u + (w - u).norm() * (na / la - nb / lb);
  if (!z.allFinite()) return false;
  const int sx = orient3d_filtered(u, w, z, x), sy = orient3d_filtered(u, w, z, y);
  return sx != kUnsettled && sy != kUnsettled && sx == -sy;
}

bool same_strict_sign(const int s[2]) { return s[0] * s[1] > 0; }

// a = (v, a1, a2), b = (v, b1, b2): a common point other than v. Every point of a but v is
// v + s (a1 - v) + t (a2 - v) with s, t >= 0 and s + t > 0, so when a1 and a2 lie strictly on
// one side of b's plane (which holds v) so does all of a but v, and the two meet only at v:
// the common case of two faces around a vertex, settled with two orientations (which the
// full test below reuses, so faces in one plane cost no more). Where the double evaluations
// of those orientations do not settle them, apart_through_vertex may, before exact arithmetic.
bool meet_beyond_vertex(const Tri& a, const Tri& b) {
  int sa[2] = {orient3d_filtered(b[0], b[1], b[2], a[1]), orient3d_filtered(b[0], b[1], b[2], a[2])};
  const bool sa_settled = sa[0] != kUnsettled && sa[1] != kUnsettled;
  if (sa_settled && same_strict_sign(sa)) return false;
  int sb[2] = {orient3d_filtered(a[0], a[1], a[2], b[1]), orient3d_filtered(a[0], a[1], a[2], b[2])};
  const bool sb_settled = sb[0] != kUnsettled && sb[1] != kUnsettled;
  if (sb_settled && same_strict_sign(sb)) return false;
  if ((!sa_settled || !sb_settled) && apart_through_vertex(a[0], a[1], a[2], b[1], b[2])) return false;
  for (int i = 0; i < 2; ++i) {
    if (sa[i] == kUnsettled) sa[i] = orient3d(b[0], b[1], b[2], a[i + 1]);
    if (sb[i] == kUnsettled) sb[i] = orient3d(a[0], a[1], a[2], b[i + 1]);
  }
  if (same_strict_sign(sa) || same_strict_sign(sb)) return false;
  return segment_meets_beyond(a[1], a[2], b, sa) || segment_meets_beyond(b[1], b[2], a, sb);
}

// a = (u, w, x), b = (u, w, y): a common point off the segment [u, w].
bool meet_beyond_edge(const Tri& a, const Tri& b) {
  const Vec3 &u = a[0], &w = a[1], &x = a[2], &y = b[2];
  if (u == w) return meet_beyond_vertex(a, b);
  // Faces that are not coplanar meet on the line uw only, in [u, w]; nor do faces that a
  // plane through uw separates (the usual case of nearly coplanar neighbours).
  if (orient3d_filtered(u, w, x, y) != kUnsettled || apart_across_edge(u, w, x, y)) return false;
  if (orient3d(u, w, x, y) != 0) return false;
  for (int axis = 0; axis < 3; ++axis) {
    const int sx = orient2d_projected(u, w, x, axis);
    // a proper: this projection maps the common plane one-to-one; a flat b gives 0 != sx.
    if (sx != 0) return sx == orient2d_projected(u, w, y, axis);
  }
  // a lies on the line uw: b meets that line in [u, w] unless it lies on it too.
  if (!collinear(u, w, y)) return false;
  auto beyond = [](const Vec3& end, const Vec3& other, const Vec3& p) {
    return p != end && on_segment(end, p, other);
  };
  return (beyond(u, w, x) && beyond(u, w, y)) || (beyond(w, u, x) && beyond(w, u, y));
}

Tri rotated(const Tri& t, int first) { return {t[first], t[(first + 1) % 3], t[(first + 2) % 3]}; }

}  // namespace

bool triangles_intersect(const TriangleRef& a, const TriangleRef& b) {
  int shared = 0, ia[3] = {0, 0, 0}, ib[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a.vertices[i] >= 0 && a.vertices[i] == b.vertices[j]) {
        ia[shared] = i;
        ib[shared] = j;
        ++shared;
      }
  switch (shared) {
    case 0:
      return hulls_meet(a.points, b.points);
    case 1: {
      Tri pb = rotated(b.points, ib[0]);
      pb[0] = a.points[ia[0]];
      return meet_beyond_vertex(rotated(a.points, ia[0]), pb);
    }
    case 2: {
      const Vec3& u = a.points[ia[0]];
      const Vec3& w = a.points[ia[1]];
      return meet_beyond_edge(Tri{u, w, a.points[3 - ia[0] - ia[1]]},
                              Tri{u, w, b.points[3 - ib[0] - ib[1]]});
    }
    default:
      return true;
  }
}

TriangleRef face_triangle(const TriMesh& mesh, FaceHandle f) {
  TriangleRef t;
  int i = 0;
  for (auto v : mesh.fv_range(f)) {
    t.points[i] = mesh.point(v);
    t.vertices[i] = v.idx();
    ++i;
  }
  return t;
}

bool faces_intersect(const TriMesh& mesh, FaceHandle f, FaceHandle g) {
  return triangles_intersect(face_triangle(mesh, f), face_triangle(mesh, g));
}

}  // namespace remesh::quality
