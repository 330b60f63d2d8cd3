#pragma once
// The geometry of one fingertip design (docs/fingers.md, SPEC §2): the tips of each finger,
// the base plate they stand on and the mount. One type, read by the search (the tip lines),
// the CAD solids, the simulator's fingers and the report's drawings; built from the job's
// settings by finger_shape().
//
// Lateral offsets are in the gripper frame of SPEC §2: along y_g from the gripping axis.
// Finger 1 (on the −x_g side) and finger 2 (on the +x_g side) each carry a list of tips;
// today's design is SPEC §2's three contacts, CP1 at 0 on finger 1 and CP2, CP3 at +d_f/2
// and −d_f/2 on finger 2. Each finger's own frame F (fingerforge/cad/finger.hpp) has
// y_F = y_g for finger 1 and y_F = −y_g for finger 2: tip_offsets_F() converts.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "fingerforge/core/settings.hpp"

namespace fingerforge {

enum class FingerMount : std::uint8_t {
  franka,  // the Franka Hand's finger interface (the gripper the paper used)
  flat,    // a generic flat flange with a settable bolt pattern
};
[[nodiscard]] const char* mount_name(FingerMount mount);                   // "franka" | "flat"
[[nodiscard]] std::optional<FingerMount> parse_mount(std::string_view name);  // nullopt otherwise

// The flat mount's flange and bolt pattern (job keys finger.flat.*).
using FlatMount = FingerShapeSettings::Flat;

inline constexpr int kFingerCount = 2;

// One tip: a vertical half-cylinder whose apex line is a contact line (SPEC §3).
struct Tip {
  double offset = 0.0;  // mm, lateral along y_g from the gripping axis (SPEC §3's u)
  double depth = 3.0;   // mm, how far its apex stands proud of the base face (h_t)
};
using TipRows = std::array<std::vector<Tip>, kFingerCount>;  // [finger 1, finger 2]

// SPEC §2's three contacts: finger 1 {0}, finger 2 {+d_f/2 (CP2), −d_f/2 (CP3)}, all h_t deep.
[[nodiscard]] TipRows three_contact_tips(double d_f, double h_t);

struct FingerShape {
  double d_f = 33.0;          // mm, the design parameter the tips were laid out from (SPEC §2)
  double tip_depth = 3.0;     // h_t, mm: the base face stands this far behind the foremost apex
  double tip_radius = 1.0;    // mm, the half-cylinders' radius
  double tip_height = 4.0;    // mm, along z, centred on the contact plane
  double base_length = 44.0;  // mm, lateral, along the tip row
  double base_width = 6.0;    // mm, plate thickness behind the base face
  double base_height = 47.0;  // mm, from the tips' bottom up to the mount datum
  FingerMount mount = FingerMount::franka;
  FlatMount flat;             // used when mount is flat
  TipRows tips = three_contact_tips(33.0, 3.0);

  // The tips of finger 1 or 2 (an assertion for any other number).
  [[nodiscard]] const std::vector<Tip>& finger_tips(int finger) const;
  // Their lateral offsets in the finger's own frame F (y_F = ±y_g), in list order.
  [[nodiscard]] std::vector<double> tip_offsets_F(int finger) const;
  // The mount datum's height above the contact plane: base_height − tip_height/2. The
  // default, 45 mm, is the Franka Hand's own fingertip depth, so its stock TCP stays valid.
  [[nodiscard]] double datum_height() const { return base_height - tip_height / 2.0; }
  // The tip spacings the base carries: base_length − 2·tip_radius − 2·kTipEdgeMargin …
  [[nodiscard]] double max_d_f() const { return base_length - 2.0 * tip_radius - 2.0 * kTipEdgeMargin; }
  // … down to 2·tip_radius + kTipGapMin.
  [[nodiscard]] double min_d_f() const { return 2.0 * tip_radius + kTipGapMin; }
};

// `shape` with SPEC §2's three contacts for d_f (and its own h_t).
[[nodiscard]] FingerShape with_three_contacts(FingerShape shape, double d_f);

// The job's finger (finger.tip_depth, finger.shape.*) for one design d_f. InputError
// "finger.mount: …" for an unknown mount; buildability is the cad module's check.
[[nodiscard]] FingerShape finger_shape(const FingerSettings& finger, double d_f);

}  // namespace fingerforge
