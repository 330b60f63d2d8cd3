// The finger settings and their limits (issue 6): what a buildable finger needs, with
// errors that name the field, the value and the limit. No OpenCASCADE here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cad/finger_shape.hpp"
#include "fingerforge/cad/finger.hpp"
#include "fingerforge/core/error.hpp"

namespace fingerforge {

namespace {

// Wall left around a bolt hole (mm), so that a hole never breaks out of the flange.
constexpr double kBoltWall = 1.0;

std::string mm(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%g mm", v);
  return b;
}

[[noreturn]] void fail(const std::string& key, const std::string& what) { throw InputError(key + ": " + what); }

void require_positive(const std::string& key, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(key, "expected a positive length in mm, found " + mm(v));
}

}  // namespace

void validate_flat_mount(const FlatMount& flat, const std::string& field, double base_length) {
  const std::string f = field + ".";
  require_positive(f + "plate_thickness", flat.plate_thickness);
  require_positive(f + "plate_depth", flat.plate_depth);
  require_positive(f + "bolt_hole_diameter", flat.bolt_hole_diameter);
  if (flat.bolts_lateral < 1) fail(f + "bolts_lateral", "expected at least 1 hole, found " + std::to_string(flat.bolts_lateral));
  if (flat.bolts_depth < 1) fail(f + "bolts_depth", "expected at least 1 row, found " + std::to_string(flat.bolts_depth));
  if (!std::isfinite(flat.counterbore_diameter) || flat.counterbore_diameter < 0.0) {
    fail(f + "counterbore_diameter", "expected 0 (none) or a diameter in mm, found " + mm(flat.counterbore_diameter));
  }
  const bool cbore = flat.counterbore_diameter > 0.0;
  if (cbore) {
    if (flat.counterbore_diameter <= flat.bolt_hole_diameter) {
      fail(f + "counterbore_diameter", mm(flat.counterbore_diameter) + " must exceed " + f + "bolt_hole_diameter " +
                                           mm(flat.bolt_hole_diameter) + " (or be 0 for none)");
    }
    if (!std::isfinite(flat.counterbore_depth) || flat.counterbore_depth <= 0.0 || flat.counterbore_depth >= flat.plate_thickness) {
      fail(f + "counterbore_depth", "expected more than 0 and less than " + f + "plate_thickness " +
                                        mm(flat.plate_thickness) + ", found " + mm(flat.counterbore_depth));
    }
  }
  const double d = cbore ? flat.counterbore_diameter : flat.bolt_hole_diameter;
  const auto check_pitch = [&](const std::string& key, double pitch, int n) {
    if (n < 2) return;
    if (!std::isfinite(pitch) || pitch < d + kBoltWall) {
      fail(key, mm(pitch) + " is too small: holes of " + mm(d) + " need a pitch of at least " + mm(d + kBoltWall));
    }
  };
  check_pitch(f + "bolt_pitch_lateral", flat.bolt_pitch_lateral, flat.bolts_lateral);
  check_pitch(f + "bolt_pitch_depth", flat.bolt_pitch_depth, flat.bolts_depth);
  const double span_lateral = (flat.bolts_lateral - 1) * flat.bolt_pitch_lateral + d + 2 * kBoltWall;
  if (span_lateral > base_length + 1e-9) {
    fail(f + "bolt_pitch_lateral", std::to_string(flat.bolts_lateral) + " holes of " + mm(d) + " at " +
                                       mm(flat.bolt_pitch_lateral) + " need " + mm(span_lateral) +
                                       " across, but the flange is finger.base_length = " + mm(base_length) + " long");
  }
  const double span_depth = (flat.bolts_depth - 1) * flat.bolt_pitch_depth + d + 2 * kBoltWall;
  if (span_depth > flat.plate_depth + 1e-9) {
    fail(f + "plate_depth", mm(flat.plate_depth) + " is too small for " + std::to_string(flat.bolts_depth) + " row(s) of " +
                                mm(d) + " holes: it must be at least " + mm(span_depth));
  }
}

namespace {

// The base and the mount of a shape (the tips are FingerDesign::validate's).
void validate_base(const FingerShape& g, const std::string& field) {
  const double tip_radius = g.tip_radius, tip_height = g.tip_height, base_length = g.base_length;
  const double base_width = g.base_width, base_height = g.base_height;
  const std::string f = field + ".";
  require_positive(f + "tip_radius", tip_radius);
  require_positive(f + "tip_height", tip_height);
  require_positive(f + "base_length", base_length);
  require_positive(f + "base_width", base_width);
  require_positive(f + "base_height", base_height);
  if (2.0 * tip_radius + 2.0 * kTipEdgeMargin > base_length) {
    fail(f + "tip_radius", mm(tip_radius) + " is too large: a tip " + mm(2.0 * tip_radius) + " wide plus " +
                               mm(kTipEdgeMargin) + " of base each side does not fit on " + f +
                               "base_length = " + mm(base_length));
  }
  if (base_height <= tip_height) {
    fail(f + "base_height", mm(base_height) + " must exceed " + f + "tip_height = " + mm(tip_height) +
                                ": the base reaches from the tips' bottom up to the mount");
  }
  if (g.mount == FingerMount::flat) validate_flat_mount(g.flat, f + "flat", base_length);
}

// Every tip of the list on the base (kTipEdgeMargin beyond its flanks) and kTipGapMin clear of
// its neighbours on the same finger. SPEC §2's list passes whenever d_f passes its own checks.
void validate_tips(const FingerShape& g, const std::string& field) {
  const std::string f = field + ".";
  for (int finger = 1; finger <= kFingerCount; ++finger) {
    std::vector<double> u = g.tip_offsets_F(finger);
    std::sort(u.begin(), u.end());
    const std::string which = "finger " + std::to_string(finger) + "'s tip at ";
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (!std::isfinite(u[i]) || std::abs(u[i]) + g.tip_radius + kTipEdgeMargin > g.base_length / 2.0 + 1e-9) {
        fail(f + "base_length", which + mm(u[i]) + " does not fit on a base of " + mm(g.base_length) +
                                    " with " + mm(kTipEdgeMargin) + " beyond its flanks");
      }
      if (i > 0 && u[i] - u[i - 1] - 2.0 * g.tip_radius < kTipGapMin - 1e-9) {
        fail(f + "tip_radius", which + mm(u[i]) + " leaves less than " + mm(kTipGapMin) + " to its neighbour at " +
                                   mm(u[i - 1]));
      }
    }
    for (const Tip& t : g.finger_tips(finger)) {
      if (!std::isfinite(t.depth) || t.depth <= 0.0 || t.depth > g.tip_depth) {
        fail(f + "tip_depth", which + mm(t.offset) + " stands " + mm(t.depth) +
                                  " proud of the base face: expected more than 0 and at most h_t = " + mm(g.tip_depth));
      }
    }
  }
}

}  // namespace

void FingerDesign::validate(const std::string& field) const {
  const std::string f = field + ".";
  const FingerShape& g = shape;
  validate_base(g, field);
  const double tip_depth = g.tip_depth, d_f = g.d_f;
  if (!std::isfinite(tip_depth) || tip_depth <= 0.0) {
    fail(f + "tip_depth",
         "the tip depth h_t must be positive (the tips stand h_t proud of the base face), found " + mm(tip_depth));
  }
  if (g.mount == FingerMount::franka && tip_depth >= detail::kFrankaMaxTipDepth) {
    fail(f + "tip_depth", mm(tip_depth) +
                              " is too deep for the Franka mount: the base face must stay in front of "
                              "the mount block, so h_t must be less than " +
                              mm(detail::kFrankaMaxTipDepth));
  }
  if (!std::isfinite(d_f) || d_f <= 0.0) fail(f + "d_f", "expected a positive distance in mm, found " + mm(d_f));
  if (d_f > g.max_d_f() + 1e-9) {
    fail(f + "d_f", mm(d_f) + " is larger than the finger: two tips of " + f + "tip_radius " + mm(g.tip_radius) +
                        " with " + mm(kTipEdgeMargin) + " of base beyond each need d_f + " +
                        mm(2.0 * g.tip_radius + 2.0 * kTipEdgeMargin) + ", and " + f + "base_length is " +
                        mm(g.base_length) + ", so d_f can be at most " + mm(g.max_d_f()));
  }
  if (d_f < g.min_d_f() - 1e-9) {
    fail(f + "d_f", mm(d_f) + " is too small: two tips of " + f + "tip_radius " + mm(g.tip_radius) +
                        " need d_f of at least " + mm(g.min_d_f()) + " to leave a " + mm(kTipGapMin) + " gap");
  }
  if (grasp_depth) {
    const double drop = g.mount == FingerMount::flat ? g.flat.plate_thickness : 0.0;
    const double clear = g.datum_height() - drop;  // the mount's lowest point above the contact plane
    if (!(clear >= *grasp_depth + kHandClearance - 1e-9)) {
      fail(f + "base_height",
           mm(g.base_height) + " puts the mount " + mm(clear) + " above the contact plane, but the grasps are " +
               mm(*grasp_depth) + " below the part's top (grasp_space.depth): the mount would hit the part; " + f +
               "base_height must be at least " + mm(*grasp_depth + kHandClearance + drop + g.tip_height / 2.0));
    }
  }
  validate_tips(g, field);
}

}  // namespace fingerforge
