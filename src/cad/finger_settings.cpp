// The finger settings and their limits (issue 6): what a buildable finger needs, with
// errors that name the field, the value and the limit. No OpenCASCADE here.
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

const char* mount_name(FingerMount mount) {
  switch (mount) {
    case FingerMount::franka:
      return "franka";
    case FingerMount::flat:
      return "flat";
  }
  return "?";
}

std::optional<FingerMount> parse_mount(std::string_view name) {
  if (name == "franka") return FingerMount::franka;
  if (name == "flat") return FingerMount::flat;
  return std::nullopt;
}

void FlatMountSettings::validate(const std::string& field, double base_length) const {
  const std::string f = field + ".";
  require_positive(f + "plate_thickness", plate_thickness);
  require_positive(f + "plate_depth", plate_depth);
  require_positive(f + "bolt_hole_diameter", bolt_hole_diameter);
  if (bolts_lateral < 1) fail(f + "bolts_lateral", "expected at least 1 hole, found " + std::to_string(bolts_lateral));
  if (bolts_depth < 1) fail(f + "bolts_depth", "expected at least 1 row, found " + std::to_string(bolts_depth));
  if (!std::isfinite(counterbore_diameter) || counterbore_diameter < 0.0) {
    fail(f + "counterbore_diameter", "expected 0 (none) or a diameter in mm, found " + mm(counterbore_diameter));
  }
  const bool cbore = counterbore_diameter > 0.0;
  if (cbore) {
    if (counterbore_diameter <= bolt_hole_diameter) {
      fail(f + "counterbore_diameter", mm(counterbore_diameter) + " must exceed " + f + "bolt_hole_diameter " +
                                           mm(bolt_hole_diameter) + " (or be 0 for none)");
    }
    if (!std::isfinite(counterbore_depth) || counterbore_depth <= 0.0 || counterbore_depth >= plate_thickness) {
      fail(f + "counterbore_depth", "expected more than 0 and less than " + f + "plate_thickness " +
                                        mm(plate_thickness) + ", found " + mm(counterbore_depth));
    }
  }
  const double d = cbore ? counterbore_diameter : bolt_hole_diameter;
  const auto check_pitch = [&](const std::string& key, double pitch, int n) {
    if (n < 2) return;
    if (!std::isfinite(pitch) || pitch < d + kBoltWall) {
      fail(key, mm(pitch) + " is too small: holes of " + mm(d) + " need a pitch of at least " + mm(d + kBoltWall));
    }
  };
  check_pitch(f + "bolt_pitch_lateral", bolt_pitch_lateral, bolts_lateral);
  check_pitch(f + "bolt_pitch_depth", bolt_pitch_depth, bolts_depth);
  const double span_lateral = (bolts_lateral - 1) * bolt_pitch_lateral + d + 2 * kBoltWall;
  if (span_lateral > base_length + 1e-9) {
    fail(f + "bolt_pitch_lateral", std::to_string(bolts_lateral) + " holes of " + mm(d) + " at " +
                                       mm(bolt_pitch_lateral) + " need " + mm(span_lateral) +
                                       " across, but the flange is finger.base_length = " + mm(base_length) + " long");
  }
  const double span_depth = (bolts_depth - 1) * bolt_pitch_depth + d + 2 * kBoltWall;
  if (span_depth > plate_depth + 1e-9) {
    fail(f + "plate_depth", mm(plate_depth) + " is too small for " + std::to_string(bolts_depth) + " row(s) of " +
                                mm(d) + " holes: it must be at least " + mm(span_depth));
  }
}

FingerGeometry finger_geometry(const FingerShapeSettings& sh) {
  FingerGeometry g;
  g.tip_radius = sh.tip_radius;
  g.tip_height = sh.tip_height;
  g.base_length = sh.base_length;
  g.base_width = sh.base_width;
  g.base_height = sh.base_height;
  const auto mount = parse_mount(sh.mount);
  if (!mount) throw InputError("finger.mount: expected 'franka' or 'flat', found '" + sh.mount + "'");
  g.mount = *mount;
  g.flat.plate_thickness = sh.flat.plate_thickness;
  g.flat.plate_depth = sh.flat.plate_depth;
  g.flat.bolts_lateral = sh.flat.bolts_lateral;
  g.flat.bolts_depth = sh.flat.bolts_depth;
  g.flat.bolt_pitch_lateral = sh.flat.bolt_pitch_lateral;
  g.flat.bolt_pitch_depth = sh.flat.bolt_pitch_depth;
  g.flat.bolt_hole_diameter = sh.flat.bolt_hole_diameter;
  g.flat.counterbore_diameter = sh.flat.counterbore_diameter;
  g.flat.counterbore_depth = sh.flat.counterbore_depth;
  return g;
}

double FingerGeometry::max_d_f() const { return base_length - 2.0 * tip_radius - 2.0 * kTipEdgeMargin; }
double FingerGeometry::min_d_f() const { return 2.0 * tip_radius + kTipGapMin; }

void FingerGeometry::validate(const std::string& field) const {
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
  if (mount == FingerMount::flat) flat.validate(f + "flat", base_length);
}

void FingerDesign::validate(const std::string& field) const {
  const std::string f = field + ".";
  geometry.validate(field);
  const FingerGeometry& g = geometry;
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
}

std::vector<double> tip_offsets(const FingerDesign& design, int finger) {
  if (finger == 1) return {0.0};
  if (finger == 2) return {-design.d_f / 2.0, design.d_f / 2.0};
  throw InputError("finger " + std::to_string(finger) + ": expected finger 1 (one tip) or 2 (two tips)");
}

}  // namespace fingerforge
