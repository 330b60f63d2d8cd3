// Point-cloud contacts (SPEC §3, §4).
#include "fingerforge/contact/point_band.hpp"

#include <algorithm>
#include <cmath>

#include "fingerforge/contact/extreme_hits.hpp"

namespace fingerforge {

PointBand point_band(const PointCloud& cloud, double z_c, double radius) {
  PointBand b;
  b.z_c = z_c;
  b.radius = radius;
  for (std::uint32_t i = 0; i < cloud.points.size(); ++i) {
    const Vec3& p = cloud.points[i];
    const double dz = p.z() - z_c;
    if (std::abs(dz) > radius) continue;
    BandPoint bp;
    bp.xy = p.head<2>();
    bp.dz = dz;
    bp.n_out_O = i < cloud.normals.size() ? cloud.normals[i] : Vec3::Zero();
    bp.index = i;
    b.points.push_back(bp);
  }
  return b;
}

namespace {

// The same arithmetic for sorted and scanned queries.
struct Projected {
  double l, s, n_dot_x;
};
Projected project(const BandPoint& p, double c, double sn) {
  return {-p.xy.x() * sn + p.xy.y() * c, p.xy.x() * c + p.xy.y() * sn, p.n_out_O.x() * c + p.n_out_O.y() * sn};
}
bool near_line(const Projected& p, double dz, double l, double r) {
  const double dl = p.l - l;
  return dl * dl + dz * dz <= r * r;
}

}  // namespace

OrientedBand::OrientedBand(const PointBand& band, double theta)
    : band_(&band), c_(std::cos(theta)), s_(std::sin(theta)) {
  pts_.reserve(band.points.size());
  for (std::uint32_t k = 0; k < band.points.size(); ++k) {
    const Projected p = project(band.points[k], c_, s_);
    pts_.push_back({p.l, p.s, p.n_dot_x, k});
  }
  std::sort(pts_.begin(), pts_.end(), [](const P& a, const P& b) { return a.l != b.l ? a.l < b.l : a.k < b.k; });
}

LineHits OrientedBand::hits(double l) const {
  const double r = band_->radius;
  auto lo = std::lower_bound(pts_.begin(), pts_.end(), l - r - 1e-9, [](const P& p, double v) { return p.l < v; });
  auto hi = std::upper_bound(lo, pts_.end(), l + r + 1e-9, [](double v, const P& p) { return v < p.l; });
  return select_extreme_hits<BandPoint>([&](const auto& emit) {
    for (auto it = lo; it != hi; ++it) {
      const BandPoint& bp = band_->points[it->k];
      if (near_line({it->l, it->s, it->n_dot_x}, bp.dz, l, r)) emit(it->s, it->n_dot_x, bp);
    }
  });
}

std::optional<double> OrientedBand::max_s_in_open_strip(double lo, double hi) const {
  auto a = std::upper_bound(pts_.begin(), pts_.end(), lo, [](double v, const P& p) { return v < p.l; });
  std::optional<double> best;
  for (auto it = a; it != pts_.end() && it->l < hi; ++it) best = best ? std::max(*best, it->s) : it->s;
  return best;
}

LineHits band_hits(const PointBand& band, double theta, double l) {
  const double c = std::cos(theta), sn = std::sin(theta);
  return select_extreme_hits<BandPoint>([&](const auto& emit) {
    for (const BandPoint& bp : band.points) {
      const Projected p = project(bp, c, sn);
      if (near_line(p, bp.dz, l, band.radius)) emit(p.s, p.n_dot_x, bp);
    }
  });
}

std::optional<double> band_max_s_in_open_strip(const PointBand& band, double theta, double lo, double hi) {
  const double c = std::cos(theta), sn = std::sin(theta);
  std::optional<double> best;
  for (const BandPoint& bp : band.points) {
    const Projected p = project(bp, c, sn);
    if (p.l > lo && p.l < hi) best = best ? std::max(*best, p.s) : p.s;
  }
  return best;
}

}  // namespace fingerforge
