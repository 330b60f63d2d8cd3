#pragma once
// A design's parameters in result.json (docs/result-json.md, DESIGN): one writer and one reader
// for every module that meets them (the design run's outputs, the report, validate).
// Header-only: users of it link nlohmann_json, as fields_json.hpp's do.
#include <nlohmann/json.hpp>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/finger_shape.hpp"

namespace fingerforge {

// {"d_f", "offset", "tips_1", "tip_depth", "d_1" (null for finger 1 with one tip)}.
[[nodiscard]] inline nlohmann::json design_to_json(const Design& d) {
  nlohmann::json j{{"d_f", d.d_f}, {"offset", d.offset}, {"tips_1", d.tips_1}, {"tip_depth", d.tip_depth}};
  j["d_1"] = d.tips_1 == 2 ? nlohmann::json(d.d_1) : nlohmann::json(nullptr);
  return j;
}

// The reader of design_to_json's object; InputError naming `where` and the key otherwise.
[[nodiscard]] inline Design design_from_json(const nlohmann::json& j, const std::string& where) {
  auto number = [&](const char* key) {
    if (!j.is_object() || !j.contains(key)) throw InputError(where + ": missing key \"" + key + "\"");
    const nlohmann::json& v = j[key];
    if (!v.is_number()) throw InputError(where + ": \"" + key + "\": expected a number, found " + v.dump());
    return v.get<double>();
  };
  Design d;
  d.d_f = number("d_f");
  d.offset = number("offset");
  d.tip_depth = number("tip_depth");
  if (!j.contains("tips_1")) throw InputError(where + ": missing key \"tips_1\"");
  const nlohmann::json& t = j["tips_1"];
  if (!t.is_number_integer() || (t.get<int>() != 1 && t.get<int>() != 2)) {
    throw InputError(where + ": \"tips_1\": expected 1 or 2, found " + t.dump());
  }
  d.tips_1 = t.get<int>();
  d.d_1 = d.tips_1 == 2 ? number("d_1") : 0.0;
  return d;
}

}  // namespace fingerforge
