#pragma once
// The `fingerforge quality` input (docs/quality.md "Input"): one JSON object with mu, three
// contacts and the optional bbox, d_f_max, cone_edges and torque_scale, read into the
// settings and the contact set that evaluate() takes. The parser is in the library so that
// it can be fuzzed (tests/fuzz/quality_fuzz.cpp) and used without the command line.
#include <string>
#include <string_view>

#include "fingerforge/grasp/grasp_matrix.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace fingerforge::grasp {

struct QualityInput {
  QualityModelSettings settings;
  ContactSet contacts{};
};

// Parses and checks the text. InputError naming the field, what was expected and what was
// found ("mu: expected a friction coefficient > 0, found 0"); invalid JSON is
// "<source>: invalid JSON: …". Unknown keys, also inside a contact, are errors.
[[nodiscard]] QualityInput parse_quality_input(std::string_view text, const std::string& source);

}  // namespace fingerforge::grasp
