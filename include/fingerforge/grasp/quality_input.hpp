#pragma once
// The `fingerforge quality` input (docs/quality.md "Input"): one JSON object with mu, three
// contacts (or four: a 2 + 2 finger, issue 17 §1) and the optional bbox, d_f_max, cone_edges,
// torque_scale and hold, read into the
// settings and the contact set that evaluate() takes. The parser is in the library so that
// it can be fuzzed (tests/fuzz/quality_fuzz.cpp) and used without the command line.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fingerforge/grasp/grasp_matrix.hpp"
#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace fingerforge::grasp {

// The optional "hold" object (docs/quality.md "Hold (SPEC §11.3)"), defaults resolved.
struct QualityHoldInput {
  double mass_g = 0.0;                   // required
  double gravity = 9.81;                 // m/s²
  double load_n = 5.0;                   // N along −z at load_point
  Vec3 load_point_O = Vec3::Zero();      // given, else the farthest of "points", else the COM
  std::vector<int> fingers;              // per contact, 1 or 2; default {1, 2, 2}, four: {1, 1, 2, 2}
  Vec3 x_g = Vec3::UnitX();              // unit; given (normalised), else finger 1's mean normal
  double grip_force = 70.0;              // N per finger, for Q_hold
  double torsion = 0.0;                  // mm, every contact
  // N/mm: with it, also the hold LP with the close's split (hold_after_close; "close" in the
  // output, f_req_close in Python).
  std::optional<double> tip_stiffness;
};

struct QualityInput {
  QualityModelSettings settings;
  std::vector<Contact> contacts;  // 3 or 4
  std::optional<QualityHoldInput> hold;
  // The contacts as the measures take them (contacts.size() must be 3, resp. 4).
  [[nodiscard]] ContactSet three() const;
  [[nodiscard]] ContactSet4 four() const;
};

// The hold LP's request for the input's contacts (requires in.hold).
[[nodiscard]] HoldRequest make_hold_request(const QualityInput& in);

// Parses and checks the text. InputError naming the field, what was expected and what was
// found ("mu: expected a friction coefficient > 0, found 0"); invalid JSON is
// "<source>: invalid JSON: …". Unknown keys, also inside a contact, are errors.
[[nodiscard]] QualityInput parse_quality_input(std::string_view text, const std::string& source);

}  // namespace fingerforge::grasp
