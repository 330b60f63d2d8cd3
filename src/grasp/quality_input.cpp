// The `fingerforge quality` input reader (docs/quality.md "Input").
#include "fingerforge/grasp/quality_input.hpp"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>

#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/epsilon.hpp"

namespace fingerforge::grasp {

namespace {

using nlohmann::json;

std::string describe(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

[[noreturn]] void expected(const std::string& field, const std::string& what, const json& found) {
  throw InputError(field + ": expected " + what + ", found " + describe(found));
}

double number(const json& v, const std::string& field, const std::string& what) {
  if (!v.is_number()) expected(field, what, v);
  const double x = v.get<double>();
  if (!std::isfinite(x)) expected(field, what, v);
  return x;
}

double positive(const json& v, const std::string& field, const std::string& what) {
  const double x = number(v, field, what);
  if (!(x > 0.0)) expected(field, what, v);
  return x;
}

Vec3 vec3(const json& v, const std::string& field) {
  const std::string what = "an array of 3 numbers";
  if (!v.is_array() || v.size() != 3) expected(field, what, v);
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    if (!v[static_cast<std::size_t>(i)].is_number()) expected(field, what, v);
    out(i) = v[static_cast<std::size_t>(i)].get<double>();
    if (!std::isfinite(out(i))) expected(field, what, v);
  }
  return out;
}

void reject_unknown_keys(const json& object, const std::string& where, std::initializer_list<const char*> keys) {
  for (const auto& item : object.items()) {
    bool known = false;
    for (const char* k : keys) known = known || item.key() == k;
    if (known) continue;
    std::string list;
    for (const char* k : keys) list += std::string(list.empty() ? "" : ", ") + k;
    throw InputError((where.empty() ? "" : where + ": ") + "unknown key \"" + item.key() + "\" (expected " + list + ")");
  }
}

}  // namespace

QualityInput parse_quality_input(std::string_view text, const std::string& source) {
  // The input is 4 levels deep (object, contacts, contact, p). Far deeper nesting is refused
  // while parsing: printing such a value in an error message recursed once per level and
  // overflowed the stack at 200,000 nested arrays (tests/fuzz/regressions/quality/).
  constexpr int kMaxDepth = 64;
  const auto limit_depth = [&](int depth, json::parse_event_t event, json&) {
    if ((event == json::parse_event_t::object_start || event == json::parse_event_t::array_start) &&
        depth >= kMaxDepth) {
      throw InputError(source + ": arrays and objects nested more than " + std::to_string(kMaxDepth) +
                       " levels deep; the quality input needs 4");
    }
    return true;
  };
  json doc;
  try {
    doc = json::parse(text.begin(), text.end(), limit_depth);
  } catch (const json::exception& e) {
    throw InputError(source + ": invalid JSON: " + e.what());
  }
  if (!doc.is_object()) expected(source, "a JSON object", doc);
  reject_unknown_keys(doc, "", {"mu", "contacts", "bbox", "d_f_max", "cone_edges", "torque_scale"});

  QualityInput in;
  if (!doc.contains("mu")) throw InputError("mu: missing (expected a friction coefficient > 0)");
  in.settings.mu = positive(doc["mu"], "mu", "a friction coefficient > 0");

  if (!doc.contains("contacts")) throw InputError("contacts: missing (expected an array of 3 contacts)");
  const json& cs = doc["contacts"];
  if (!cs.is_array() || cs.size() != kNumContacts) {
    expected("contacts", "an array of 3 contacts {\"p\": [x, y, z], \"n\": [x, y, z]}", cs);
  }
  for (int i = 0; i < kNumContacts; ++i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    const json& c = cs[static_cast<std::size_t>(i)];
    if (!c.is_object()) expected(where, "an object {\"p\": [x, y, z], \"n\": [x, y, z]}", c);
    reject_unknown_keys(c, where, {"p", "n"});
    if (!c.contains("p")) throw InputError(where + ".p: missing (expected an array of 3 numbers)");
    if (!c.contains("n")) throw InputError(where + ".n: missing (expected an array of 3 numbers)");
    in.contacts[static_cast<std::size_t>(i)].p_O = vec3(c["p"], where + ".p");
    in.contacts[static_cast<std::size_t>(i)].n_O = vec3(c["n"], where + ".n");
  }
  validate_contacts(in.contacts);  // zero-length normals

  if (doc.contains("bbox")) {
    const json& b = doc["bbox"];
    const std::string what = "an array of 2 positive numbers [L_x, L_y]";
    if (!b.is_array() || b.size() != 2) expected("bbox", what, b);
    in.settings.bbox = Vec2(positive(b[0], "bbox", what), positive(b[1], "bbox", what));
  }
  if (doc.contains("d_f_max")) in.settings.d_f_max = positive(doc["d_f_max"], "d_f_max", "a positive length (mm)");
  if (doc.contains("cone_edges")) {
    const json& m = doc["cone_edges"];
    const std::string what = "an integer >= 3";
    const double x = number(m, "cone_edges", what);
    // At most kMaxConeEdges: ε's hull takes minutes beyond it (the limit was 1000: over 2 min).
    if (x != std::floor(x) || x < 3.0 || x > kMaxConeEdges) {
      expected("cone_edges", what + " (at most " + std::to_string(kMaxConeEdges) + ")", m);
    }
    in.settings.cone_edges = static_cast<int>(x);
  }
  if (doc.contains("torque_scale")) {
    in.settings.torque_scale = positive(doc["torque_scale"], "torque_scale", "a positive length (mm)");
  }
  return in;
}

}  // namespace fingerforge::grasp
