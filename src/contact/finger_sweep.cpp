// The finger-collision region's extent (SPEC §11.2).
#include "fingerforge/contact/finger_sweep.hpp"

#include <algorithm>
#include <cmath>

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
}

SweepIndex::SweepIndex(const PointCloud& cloud_O, double z_lo, double z_hi) {
  for (const Vec3& v : cloud_O.points) {
    if (v.z() < z_lo || v.z() > z_hi) continue;
    polygons_.push_back({static_cast<std::uint32_t>(xy_.size()), 1, v.head<2>(), 0.0});
    xy_.push_back(v.head<2>());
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
  const double slack = 1e-9;  // as OrientedSweep::extent's bound
  double l[8], x[8];
  for (const SweepIndex::Polygon& p : index.polygons_) {
    const double lc = -sn * p.centre.x() + c * p.centre.y();
    if (lc + p.radius + slack < lo || lc - p.radius - slack > hi) continue;
    // A triangle clipped to the height band has at most 5 vertices.
    for (std::uint32_t i = 0; i < p.count; ++i) {
      const Vec2& v = index.xy_[p.first + i];
      l[i] = -sn * v.x() + c * v.y();
      x[i] = c * v.x() + sn * v.y();
    }
    clip_extent(l, x, p.count, lo, hi, e);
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
