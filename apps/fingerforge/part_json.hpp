#pragma once
// The JSON form of a part model, shared by `inspect --json` and `demo`.
#include <nlohmann/json.hpp>

#include "fingerforge/part/part.hpp"

namespace fingerforge::cli {

// density in g/cm³; 0 leaves mass out and gives inertia per unit density (mm⁵).
nlohmann::json part_to_json(const Part& part, double density_g_per_cm3 = 0.0);

}  // namespace fingerforge::cli
