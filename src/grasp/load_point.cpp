// The load point of SPEC §11.3 (docs/quality.md "The load point"): brute force and an index of
// the points that can be farthest.
//
// Why the index gives the brute force's answer bit for bit: the horizontal distance d(p) to the
// triangle T (a convex set) is convex, so its maximum over the points is attained on their
// horizontal convex hull's boundary. More precisely, if p lies at depth δ inside the hull and
// d(p) > 0, the ray from p's nearest point of T through p leaves the hull at some b with
// d(b) = d(p) + |b − p| ≥ d(p) + δ, so d(p) ≤ max − δ. A point deeper than kDepth·(1 + S) (S the
// points' largest horizontal coordinate) therefore loses to a candidate by far more than the
// rounding of d (a few ulp of S + the triangle's size), and can be dropped; every other point is
// kept, in index order, so ties go to the lower index as in the brute force. If every point is
// inside T (all distances 0), the brute force answers index 0: the index always keeps point 0.
// A triangle so large or far away that rounding of d approaches kDepth·(1 + S) falls back to
// the brute force over all points.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/hold.hpp"

namespace fingerforge::grasp {

namespace {

constexpr double kDepth = 1e-8;      // relative depth inside the hull beyond which a point is dropped
constexpr double kRounding = 1e-12;  // relative bound used for the rounding of d (≫ its few ulp)

struct Triangle2 {
  Vec2 a, b, c;
  double area;
};

double cross2(const Vec2& u, const Vec2& v, const Vec2& p) {
  return (v.x() - u.x()) * (p.y() - u.y()) - (v.y() - u.y()) * (p.x() - u.x());
}

Triangle2 horizontal(const std::array<Vec3, 3>& tri) {
  Triangle2 t{tri[0].head<2>(), tri[1].head<2>(), tri[2].head<2>(), 0.0};
  t.area = cross2(t.a, t.b, t.c);
  return t;
}

double segment_distance(const Vec2& p, const Vec2& u, const Vec2& v) {
  const Vec2 d = v - u;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - u).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (p - (u + t * d)).norm();
}

// The horizontal distance from p to the triangle (0 inside). One function for both searches, so
// that they compute the same bits.
double distance(const Vec3& v, const Triangle2& t) {
  const Vec2 p = v.head<2>();
  double d = std::min({segment_distance(p, t.a, t.b), segment_distance(p, t.b, t.c), segment_distance(p, t.c, t.a)});
  if (t.area != 0) {
    const double s = t.area > 0 ? 1.0 : -1.0;
    if (s * cross2(t.a, t.b, p) >= 0 && s * cross2(t.b, t.c, p) >= 0 && s * cross2(t.c, t.a, p) >= 0) d = 0;
  }
  return d;
}

// Four contacts: their horizontal convex hull, counter-clockwise (the distance to the hull of
// the contacts is convex as the triangle's is, so the index's argument holds unchanged).
struct Hull2 {
  std::array<Vec2, 8> v{};
  int n = 0;  // 1 … 4 vertices; up to 6 when rounding makes nearly collinear contacts turn both ways
};

Hull2 horizontal(const std::array<Vec3, 4>& c) {
  std::array<Vec2, 4> p{};
  for (int i = 0; i < 4; ++i) p[static_cast<std::size_t>(i)] = c[static_cast<std::size_t>(i)].head<2>();
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  // Andrew's monotone chain, collinear points dropped.
  std::array<Vec2, 8> h{};
  int k = 0;
  for (int i = 0; i < 4; ++i) {
    while (k >= 2 && cross2(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], p[static_cast<std::size_t>(i)]) <= 0) --k;
    h[static_cast<std::size_t>(k++)] = p[static_cast<std::size_t>(i)];
  }
  for (int i = 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross2(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], p[static_cast<std::size_t>(i)]) <= 0) --k;
    h[static_cast<std::size_t>(k++)] = p[static_cast<std::size_t>(i)];
  }
  Hull2 out;
  out.n = std::max(1, k - 1);
  for (int i = 0; i < out.n; ++i) out.v[static_cast<std::size_t>(i)] = h[static_cast<std::size_t>(i)];
  return out;
}

double distance(const Vec3& v, const Hull2& h) {
  const Vec2 p = v.head<2>();
  if (h.n == 1) return (p - h.v[0]).norm();
  double d = std::numeric_limits<double>::infinity();
  bool inside = h.n >= 3;
  for (int i = 0; i < h.n; ++i) {
    const Vec2& a = h.v[static_cast<std::size_t>(i)];
    const Vec2& b = h.v[static_cast<std::size_t>((i + 1) % h.n)];
    d = std::min(d, segment_distance(p, a, b));
    if (cross2(a, b, p) < 0) inside = false;
  }
  return inside ? 0.0 : d;
}

// Over points[index[k]] (or every point when index is empty), in order: the first farthest.
template <class Points, class Index, class Shape>
LoadPoint search(const Points& points, const Index& index, std::size_t count, const Shape& t) {
  LoadPoint best;
  best.distance = -1;
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3& v = points[k];
    const double d = distance(v, t);
    if (d > best.distance) {
      best.distance = d;
      best.p_O = v;
      best.index = index(k);
    }
  }
  best.distance = std::max(best.distance, 0.0);
  return best;
}

double horizontal_extent(const Vec3& p) { return std::max(std::abs(p.x()), std::abs(p.y())); }

}  // namespace

LoadPoint farthest_point(std::span<const Vec3> points, const std::array<Vec3, 3>& triangle_O) {
  return search(points, [](std::size_t k) { return k; }, points.size(), horizontal(triangle_O));
}

LoadPoint farthest_point_of_four(std::span<const Vec3> points, const std::array<Vec3, 4>& contacts_O) {
  return search(points, [](std::size_t k) { return k; }, points.size(), horizontal(contacts_O));
}

LoadPointIndex::LoadPointIndex(std::span<const Vec3> points) : all_(points.begin(), points.end()) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError("load point index: point " + std::to_string(i) + " has a non-finite coordinate");
    }
    extent_ = std::max(extent_, horizontal_extent(points[i]));
  }
  // The horizontal hull's vertices, counter-clockwise (Andrew's monotone chain, collinear
  // points dropped: they are kept below as candidates, being at depth 0).
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    const Vec3& p = points[i];
    const Vec3& q = points[j];
    return p.x() < q.x() || (p.x() == q.x() && (p.y() < q.y() || (p.y() == q.y() && i < j)));
  });
  std::vector<Vec2> hull;
  auto turn = [](const Vec2& o, const Vec2& a, const Vec2& b) { return cross2(o, a, b); };
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t base = hull.size();
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Vec2 p = points[order[pass == 0 ? k : order.size() - 1 - k]].head<2>();
      while (hull.size() >= base + 2 && turn(hull[hull.size() - 2], hull.back(), p) <= 0) hull.pop_back();
      hull.push_back(p);
    }
    if (hull.size() > base) hull.pop_back();  // the last point starts the other chain (none without points)
  }
  const double depth = kDepth * (1.0 + extent_);
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool keep = i == 0 || hull.size() < 3;  // a flat hull has no inside: every point stays
    for (std::size_t e = 0; !keep && e < hull.size(); ++e) {
      const Vec2& a = hull[e];
      const Vec2& b = hull[(e + 1) % hull.size()];
      const double len = (b - a).norm();
      keep = !(len > 0.0) || cross2(a, b, points[i].head<2>()) / len <= depth;
    }
    if (keep) {
      candidates_.push_back(i);
      points_.push_back(points[i]);
    }
  }
}

template <std::size_t N, class Shape>
LoadPoint LoadPointIndex::farthest_of(const std::array<Vec3, N>& contacts_O, const Shape& t) const {
  double reach = extent_;
  for (const Vec3& p : contacts_O) reach = std::max(reach, horizontal_extent(p));
  if (!std::isfinite(reach) || kRounding * (1.0 + extent_ + reach) > kDepth * (1.0 + extent_)) {
    return search(all_, [](std::size_t k) { return k; }, all_.size(), t);  // far contacts: brute force
  }
  return search(points_, [&](std::size_t k) { return candidates_[k]; }, points_.size(), t);
}

LoadPoint LoadPointIndex::farthest(const std::array<Vec3, 3>& triangle_O) const {
  return farthest_of(triangle_O, horizontal(triangle_O));
}

LoadPoint LoadPointIndex::farthest_of_four(const std::array<Vec3, 4>& contacts_O) const {
  return farthest_of(contacts_O, horizontal(contacts_O));
}

}  // namespace fingerforge::grasp
