#pragma once
// The part's exact cross-section at the contact plane z = z_c and the tip-line queries on
// it (SPEC §3, §4 item 3). Every tip line lies in that plane, so its first and last hits
// with the mesh are its hits with the section's segments: exact ray–triangle
// intersection reduced to 2-D, in double precision.
#include <cstdint>
#include <optional>
#include <vector>

#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"

namespace fingerforge {

// Where one triangle crosses the plane: a segment (a == b when it only touches it).
struct SectionSegment {
  Vec2 a = Vec2::Zero();       // (x, y) in O, mm
  Vec2 b = Vec2::Zero();
  Vec3 n_out_O = Vec3::Zero(); // outward unit normal of the face
  std::uint32_t face = 0;      // triangle index in the mesh
};

// The index the extreme-hit rule breaks ties by (contact/extreme_hits.hpp).
[[nodiscard]] inline std::uint32_t hit_index(const SectionSegment& g) { return g.face; }

struct Section {
  double z_c = 0.0;
  std::vector<SectionSegment> segments;  // in face order
};

// Faces lying in the plane are parallel to every tip line and are left out.
[[nodiscard]] Section cross_section(const TriangleMesh& mesh_O, double z_c);

// One extreme hit of a tip line.
struct LineHit {
  bool hit = false;
  double s = 0.0;               // position along x_g, mm
  Vec3 n_out_O = Vec3::Zero();  // outward normal of the chosen face
  std::uint32_t face = 0;
};

struct LineHits {
  LineHit first;  // smallest s: finger 1's contact, closing along +x_g
  LineHit last;   // largest s: finger 2's contacts, closing along −x_g
};

// Ties within this distance along the line are one hit on an edge or vertex (SPEC §3).
inline constexpr double kEdgeTieMm = 1e-9;

// The section seen in the gripper axes of one θ: x_g = (cos θ, sin θ, 0),
// y_g = (−sin θ, cos θ, 0). Build once per θ; query every lateral offset on it.
class OrientedSection {
 public:
  OrientedSection(const Section& section, double theta);

  // Hits of the line L(s) = lateral·y_g + z_c·z + s·x_g. On an edge or vertex the face
  // that faces the finger most wins: for `first` the least n_out·x_g, for `last` the greatest.
  [[nodiscard]] LineHits hits(double lateral) const;

  // sup of s over the section's points whose lateral offset lies in the open interval
  // (lo, hi); nullopt when no point of the section lies there (SPEC §4 item 3).
  [[nodiscard]] std::optional<double> max_s_in_open_strip(double lo, double hi) const;

  [[nodiscard]] double theta() const { return theta_; }
  [[nodiscard]] Vec3 x_g() const { return {c_, s_, 0.0}; }
  [[nodiscard]] Vec3 y_g() const { return {-s_, c_, 0.0}; }

 private:
  struct Seg {
    double l0, l1;   // lateral offsets of the endpoints, l0 ≤ l1
    double s0, s1;   // positions along x_g at l0 and l1
    double n_dot_x;  // n_out · x_g
    std::uint32_t index;  // into the section's segments
  };
  const Section* section_;
  double theta_, c_, s_;
  std::vector<Seg> segs_;  // sorted by l0
  double max_len_ = 0.0;   // longest l1 − l0: bounds the search window
};

// The same hits as OrientedSection(section, theta).hits(lateral), bitwise, by one scan of
// every segment: the slow reference for single queries at arbitrary θ.
[[nodiscard]] LineHits section_hits(const Section& section, double theta, double lateral);

// A bounding-volume hierarchy (leaves of two segments) over the section's segments for single queries at arbitrary
// θ (the perturbed poses of Q_r): the same hits as section_hits, bitwise, visiting only the
// boxes the line crosses. Keeps a pointer to the section, which must outlive it.
class SectionIndex {
 public:
  SectionIndex() = default;
  explicit SectionIndex(const Section& section);
  [[nodiscard]] LineHits hits(double theta, double lateral) const;
  // The same as OrientedSection(section, theta).max_s_in_open_strip(lo, hi), bitwise (SPEC §4
  // item 3 at a perturbed pose, §11.4), visiting only the boxes the strip meets.
  [[nodiscard]] std::optional<double> max_s_in_open_strip(double theta, double lo, double hi) const;

 private:
  // Calls visit(segment) for every segment in a leaf whose box may meet the lateral band
  // [lo, hi] at θ (c = cos θ, sn = sin θ): the one tree walk of hits() and max_s_in_open_strip().
  template <class Visit>
  void walk_band(double c, double sn, double lo, double hi, const Visit& visit) const;
  struct Node {
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // box of the segments below
    std::uint32_t first = 0;  // leaf: first index into order_; inner: left child (right = left + 1)
    std::uint32_t count = 0;  // leaf: number of segments; inner: 0
  };
  const Section* section_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;  // segment indices, leaves contiguous
  double margin_ = 0.0;               // box test slack for rounding
};

}  // namespace fingerforge
