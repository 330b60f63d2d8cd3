// The finger-collision region's extent (SPEC §11.2).
#include "fingerforge/contact/finger_sweep.hpp"

#include <algorithm>
#include <cmath>

#include "fingerforge/core/error.hpp"

namespace fingerforge {

namespace {

// Sutherland–Hodgman against one horizontal plane: keeps the points with sign·(z − z0) ≥ 0.
void clip_z(const std::vector<Vec3>& in, double z0, double sign, std::vector<Vec3>& out) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = in[(i + n - 1) % n];
    const Vec3& b = in[i];
    const double da = sign * (a.z() - z0), db = sign * (b.z() - z0);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      out.push_back(a + t * (b - a));
    }
    if (db >= 0) out.push_back(b);
  }
}

void add_extreme(SweepExtent& e, double s) {
  if (!e.any) {
    e = {true, s, s};
    return;
  }
  e.min_s = std::min(e.min_s, s);
  e.max_s = std::max(e.max_s, s);
}

// The extremes of s over one polygon (vertices in (l, s)) clipped to l ∈ [lo, hi]: its
// vertices inside the band and its edges' crossings of the band's two boundaries.
void clip_extent(const double* l, const double* s, std::uint32_t n, double lo, double hi, SweepExtent& e) {
  for (std::uint32_t i = 0; i < n; ++i) {
    if (l[i] >= lo && l[i] <= hi) add_extreme(e, s[i]);
  }
  if (n < 2) return;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    if (n == 2 && j == 0) break;  // a segment has one edge
    for (const double b : {lo, hi}) {
      const double da = l[i] - b, db = l[j] - b;
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
        const double t = da / (da - db);
        add_extreme(e, s[i] + t * (s[j] - s[i]));
      }
    }
  }
}

}  // namespace

SweepIndex::SweepIndex(const TriangleMesh& mesh_O, double z_lo, double z_hi) {
  std::vector<Vec3> poly, tmp;
  for (const Triangle& t : mesh_O.triangles) {
    const Vec3& a = mesh_O.vertices[t[0]];
    const Vec3& b = mesh_O.vertices[t[1]];
    const Vec3& c = mesh_O.vertices[t[2]];
    if (std::max({a.z(), b.z(), c.z()}) < z_lo || std::min({a.z(), b.z(), c.z()}) > z_hi) continue;
    poly = {a, b, c};
    clip_z(poly, z_lo, 1.0, tmp);
    clip_z(tmp, z_hi, -1.0, poly);
    if (poly.empty()) continue;
    Polygon p;
    p.first = static_cast<std::uint32_t>(xy_.size());
    p.count = static_cast<std::uint32_t>(poly.size());
    Vec2 lo = poly[0].head<2>(), hi = lo;
    for (const Vec3& v : poly) {
      xy_.push_back(v.head<2>());
      lo = lo.cwiseMin(v.head<2>());
      hi = hi.cwiseMax(v.head<2>());
    }
    p.centre = 0.5 * (lo + hi);
    p.radius = 0.5 * (hi - lo).norm();
    polygons_.push_back(p);
  }
  build_tree();
}

SweepIndex::SweepIndex(const PointCloud& cloud_O, double z_lo, double z_hi) {
  for (const Vec3& v : cloud_O.points) {
    if (v.z() < z_lo || v.z() > z_hi) continue;
    polygons_.push_back({static_cast<std::uint32_t>(xy_.size()), 1, v.head<2>(), 0.0});
    xy_.push_back(v.head<2>());
  }
  build_tree();
}

void SweepIndex::build_tree() {
  const std::size_t n = polygons_.size();
  nodes_.clear();
  order_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order_[i] = i;
  if (n == 0) return;
  // Median splits of the polygons' centres along the longer box side; leaves of up to 4.
  struct Build {
    std::uint32_t node, begin, end;
  };
  nodes_.push_back({});
  std::vector<Build> stack{{0, 0, static_cast<std::uint32_t>(n)}};
  while (!stack.empty()) {
    const Build b = stack.back();
    stack.pop_back();
    Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY), clo = lo, chi = hi;
    for (std::uint32_t k = b.begin; k < b.end; ++k) {
      const Polygon& p = polygons_[order_[k]];
      for (std::uint32_t i = 0; i < p.count; ++i) {
        lo = lo.cwiseMin(xy_[p.first + i]);
        hi = hi.cwiseMax(xy_[p.first + i]);
      }
      clo = clo.cwiseMin(p.centre);
      chi = chi.cwiseMax(p.centre);
    }
    Node node;
    node.centre = 0.5 * (lo + hi);
    node.radius = 0.5 * (hi - lo).norm();
    if (b.end - b.begin <= 4) {
      node.first = b.begin;
      node.count = b.end - b.begin;
      nodes_[b.node] = node;
      continue;
    }
    const int axis = (chi.x() - clo.x()) >= (chi.y() - clo.y()) ? 0 : 1;
    const std::uint32_t mid = b.begin + (b.end - b.begin) / 2;
    std::nth_element(order_.begin() + b.begin, order_.begin() + mid, order_.begin() + b.end,
                     [&](std::uint32_t x, std::uint32_t y) {
                       const double cx = polygons_[x].centre[axis], cy = polygons_[y].centre[axis];
                       return cx != cy ? cx < cy : x < y;
                     });
    node.first = static_cast<std::uint32_t>(nodes_.size());
    node.count = 0;
    nodes_[b.node] = node;
    nodes_.emplace_back();
    nodes_.emplace_back();
    stack.push_back({node.first, b.begin, mid});
    stack.push_back({node.first + 1, mid, b.end});
  }
}

OrientedSweep::OrientedSweep(const SweepIndex& index, double theta)
    : index_(&index), c_(std::cos(theta)), s_(std::sin(theta)) {
  l_.resize(index.xy_.size());
  x_.resize(index.xy_.size());
  for (std::size_t i = 0; i < index.xy_.size(); ++i) {
    const Vec2& p = index.xy_[i];
    l_[i] = -s_ * p.x() + c_ * p.y();
    x_[i] = c_ * p.x() + s_ * p.y();
  }
}

SweepExtent OrientedSweep::extent(double lo, double hi) const {
  SweepExtent e;
  // Rounding in a vertex's rotated offset is far below this; the bound only skips work.
  const double slack = 1e-9;
  for (const SweepIndex::Polygon& p : index_->polygons_) {
    const double lc = -s_ * p.centre.x() + c_ * p.centre.y();
    if (lc + p.radius + slack < lo || lc - p.radius - slack > hi) continue;
    clip_extent(l_.data() + p.first, x_.data() + p.first, p.count, lo, hi, e);
  }
  return e;
}

SweepExtent sweep_extent(const SweepIndex& index, double theta, double lo, double hi) {
  const double c = std::cos(theta), sn = std::sin(theta);
  SweepExtent e;
  if (index.nodes_.empty()) return e;
  // Rounding in a rotated offset is far below this; the bounds only skip work. A skipped node
  // holds no vertex (nor, by convexity, any clipped point) beyond both extremes found so far, so
  // the min and max are those of clipping every polygon, bitwise.
  const double slack = 1e-9;
  double l[8], x[8];
  // Depth first, the child nearer an open extreme first: a stack of node indices.
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const SweepIndex::Node& nd = index.nodes_[stack[--top]];
    const double lc = -sn * nd.centre.x() + c * nd.centre.y();
    if (lc + nd.radius + slack < lo || lc - nd.radius - slack > hi) continue;
    if (e.any) {
      const double xc = c * nd.centre.x() + sn * nd.centre.y();
      if (xc + nd.radius + slack < e.max_s && xc - nd.radius - slack > e.min_s) continue;
    }
    if (nd.count == 0) {
      // Median splits: depth ≤ log2(polygons) + 1, one pending sibling per level.
      FF_ASSERT(top + 2 <= 64, "the sweep tree is shallower than 62 levels");
      stack[top++] = nd.first + 1;
      stack[top++] = nd.first;
      continue;
    }
    for (std::uint32_t k = nd.first; k < nd.first + nd.count; ++k) {
      const SweepIndex::Polygon& p = index.polygons_[index.order_[k]];
      const double plc = -sn * p.centre.x() + c * p.centre.y();
      if (plc + p.radius + slack < lo || plc - p.radius - slack > hi) continue;
      // A triangle clipped to the height band has at most 5 vertices.
      for (std::uint32_t i = 0; i < p.count; ++i) {
        const Vec2& v = index.xy_[p.first + i];
        l[i] = -sn * v.x() + c * v.y();
        x[i] = c * v.x() + sn * v.y();
      }
      clip_extent(l, x, p.count, lo, hi, e);
    }
  }
  return e;
}

SweepExtent sweep_extent_reference(const SweepIndex& index, double theta, double lo, double hi) {
  const double c = std::cos(theta), s = std::sin(theta);
  SweepExtent e;
  std::vector<double> l, x;
  for (const SweepIndex::Polygon& p : index.polygons_) {
    l.clear();
    x.clear();
    for (std::uint32_t i = 0; i < p.count; ++i) {
      const Vec2& v = index.xy_[p.first + i];
      l.push_back(-s * v.x() + c * v.y());
      x.push_back(c * v.x() + s * v.y());
    }
    clip_extent(l.data(), x.data(), p.count, lo, hi, e);
  }
  return e;
}

}  // namespace fingerforge
