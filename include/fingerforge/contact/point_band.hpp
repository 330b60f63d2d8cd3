#pragma once
// Contacts on an oriented point cloud (SPEC §3): the points within the search radius r_pc
// of a tip line; the extreme one along x_g is the contact and its stored normal, negated,
// the contact normal. For the finger-base check the section is the set of points within
// r_pc of the contact plane (SPEC §4 item 3).
//
// Every tip line lies in the plane z = z_c, so only the points of the band |z − z_c| ≤ r_pc
// can be near one; seen along θ, a point is within r_pc of the line at lateral offset l iff
// (l_p − l)² + dz² ≤ r_pc². Sorting the band by l_p per θ answers every line of that θ by a
// binary search; a k-d tree (nanoflann) would need many radius searches along each line for
// the same answer, so none is used (docs/design.md).
#include <cstdint>
#include <optional>
#include <vector>

#include "fingerforge/contact/section.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

struct BandPoint {
  Vec2 xy = Vec2::Zero();       // (x, y) in O, mm
  double dz = 0.0;              // z − z_c
  Vec3 n_out_O = Vec3::Zero();  // stored outward unit normal
  std::uint32_t index = 0;      // into the cloud
};

[[nodiscard]] inline std::uint32_t hit_index(const BandPoint& p) { return p.index; }

struct PointBand {
  double z_c = 0.0;
  double radius = 0.5;          // r_pc, mm
  std::vector<BandPoint> points;
};

[[nodiscard]] PointBand point_band(const PointCloud& cloud_O, double z_c, double radius);

// The band seen along one θ; the same contract as OrientedSection.
class OrientedBand {
 public:
  OrientedBand(const PointBand& band, double theta);
  [[nodiscard]] LineHits hits(double lateral) const;
  [[nodiscard]] std::optional<double> max_s_in_open_strip(double lo, double hi) const;
  [[nodiscard]] Vec3 x_g() const { return {c_, s_, 0.0}; }
  [[nodiscard]] Vec3 y_g() const { return {-s_, c_, 0.0}; }

 private:
  struct P {
    double l, s, n_dot_x;
    std::uint32_t k;  // into band.points
  };
  const PointBand* band_;
  double c_, s_;
  std::vector<P> pts_;  // sorted by l
};

// One query at an arbitrary θ by a scan of the band: bitwise the same as OrientedBand.
[[nodiscard]] LineHits band_hits(const PointBand& band, double theta, double lateral);
// The same for OrientedBand's max_s_in_open_strip, bitwise.
[[nodiscard]] std::optional<double> band_max_s_in_open_strip(const PointBand& band, double theta, double lo, double hi);

}  // namespace fingerforge
