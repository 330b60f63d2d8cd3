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
#include <string>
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

// One fingertip design (issue 17 §1, docs/design.md "The design space"): a point of the job's
// design space. The defaults besides d_f are the paper's finger (SPEC §2).
struct Design {
  double d_f = 33.0;       // mm, finger 2's tip spacing
  double offset = 0.0;     // mm, finger 1's tip row along y_g from finger 2's centre
  int tips_1 = 1;          // finger 1's tips: 1 (three contacts) or 2 (four)
  double d_1 = 0.0;        // mm, finger 1's tip spacing (tips_1 = 2; 0 otherwise)
  double tip_depth = 3.0;  // h_t, mm
  bool operator==(const Design&) const = default;
  [[nodiscard]] int contacts() const { return tips_1 + 2; }
  // The paper's finger: one tip on finger 1, on finger 2's centre.
  [[nodiscard]] bool paper_layout() const { return tips_1 == 1 && offset == 0.0; }
};
// The tips of a design: finger 1 {offset} or {offset + d_1/2, offset − d_1/2}, finger 2
// {+d_f/2 (CP2), −d_f/2 (CP3)}, all h_t deep. The paper's design gives three_contact_tips.
[[nodiscard]] TipRows design_tips(const Design& d);
// The job's design space in its fixed order: tips_1, then d_1 (finger 1 with two tips only;
// each d_f's own when finger.d_1 is null), offset, tip_depth, and d_f innermost in the job's
// order, so that a d_f-only job's designs are its d_f list.
[[nodiscard]] std::vector<Design> design_space(const FingerSettings& finger);
// The number of designs design_space() gives, without building them (in floating point: a
// product of large ranges may not fit 64 bits).
[[nodiscard]] double design_space_size(const FingerSettings& finger);
// SPEC §7's tie rule among designs of equal FS, extended to the design vector: fewer tips on
// finger 1, then the smaller d_f, the smaller |offset|, the smaller offset, the shallower tips,
// the narrower d_1. True when a is preferred to b.
[[nodiscard]] bool design_precedes(const Design& a, const Design& b);
// A design's store key beyond d_f (schema 6, issue 17 §1): '' for the paper's finger (one tip on
// finger 1 at offset 0) when the job has one h_t (the part's key holds it); otherwise its
// quantised offset, finger 1's tips and d_1, and h_t when the job searches it. Used by the
// search's store, the report and the validation alike.
[[nodiscard]] std::string design_key(const Design& d, const FingerSettings& finger);
// A design's file-name stem in the report's figures: "df31" as always for a job that searches d_f
// alone, else "df31_om4_t2_d20_h2p5" with each parameter beyond d_f (offset, finger 1's tips
// and d_1, h_t; '.' → 'p', '-' → 'm', as the d_f stems).
[[nodiscard]] std::string design_stem(const Design& d, const FingerSettings& finger);
// A number in a file name: "%g" with '.' → 'p' and '-' → 'm' ("12p5", "m4").
[[nodiscard]] std::string stem_number(double v);
// "d_f = 21 mm" — and ", offset = 2 mm", ", 2 tips at d_1 = 10 mm", ", h_t = 3 mm" for each
// parameter the job's space varies or sets away from the paper's (finger.beyond_d_f()).
[[nodiscard]] std::string design_label(const Design& d, const FingerSettings& finger);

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

// The job's finger (finger.shape.*) for one design. InputError "finger.mount: …" for an
// unknown mount; buildability is the cad module's check.
[[nodiscard]] FingerShape finger_shape(const FingerSettings& finger, const Design& d);
// The same for d_f with the job's first value of every other parameter (a d_f-only job's design).
[[nodiscard]] FingerShape finger_shape(const FingerSettings& finger, double d_f);
// That design: d_f with the job's first value of every other parameter.
[[nodiscard]] Design design_of(const FingerSettings& finger, double d_f);

}  // namespace fingerforge
