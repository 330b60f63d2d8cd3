// The `fingerforge quality` input reader (docs/quality.md "Input").
#include "fingerforge/grasp/quality_input.hpp"

#include <cmath>
#include <initializer_list>
#include <vector>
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

double non_negative(const json& v, const std::string& field, const std::string& what) {
  const double x = number(v, field, what);
  if (!(x >= 0.0)) expected(field, what, v);
  return x;
}

Vec3 nonzero_direction(const json& v, const std::string& field) {
  const Vec3 d = vec3(v, field);
  if (!(d.norm() > 0.0)) throw InputError(field + ": zero-length vector (expected a non-zero direction)");
  return d.normalized();
}

QualityHoldInput parse_hold(const json& h, const std::vector<Contact>& contacts) {
  const std::string object = "an object {\"mass\": g, ...}";
  if (!h.is_object()) expected("hold", object, h);
  reject_unknown_keys(h, "hold",
                      {"mass", "gravity", "load", "load_point", "points", "fingers", "x_g", "grip_force", "torsion",
                       "tip_stiffness"});
  QualityHoldInput out;
  if (!h.contains("mass")) throw InputError("hold.mass: missing (expected the part's mass >= 0, in g)");
  out.mass_g = non_negative(h["mass"], "hold.mass", "a mass >= 0 (g)");
  if (h.contains("gravity")) out.gravity = non_negative(h["gravity"], "hold.gravity", "an acceleration >= 0 (m/s^2)");
  if (h.contains("load")) out.load_n = non_negative(h["load"], "hold.load", "a force >= 0 (N)");
  if (h.contains("grip_force")) out.grip_force = positive(h["grip_force"], "hold.grip_force", "a force > 0 (N)");
  if (h.contains("torsion")) out.torsion = non_negative(h["torsion"], "hold.torsion", "a torsional friction length >= 0 (mm)");
  if (h.contains("tip_stiffness")) {
    out.tip_stiffness = positive(h["tip_stiffness"], "hold.tip_stiffness", "a tip stiffness > 0 (N/mm)");
  }
  const std::size_t n = contacts.size();
  out.fingers = n == 4 ? std::vector<int>{1, 1, 2, 2} : std::vector<int>{1, 2, 2};
  if (h.contains("fingers")) {
    const json& f = h["fingers"];
    const std::string what = "an array of " + std::to_string(n) + " fingers (one per contact), each 1 or 2";
    if (!f.is_array() || f.size() != n) expected("hold.fingers", what, f);
    for (std::size_t i = 0; i < n; ++i) {
      if (!f[i].is_number_integer() || (f[i].get<long long>() != 1 && f[i].get<long long>() != 2)) {
        expected("hold.fingers", what, f);
      }
      out.fingers[i] = static_cast<int>(f[i].get<long long>());
    }
  }
  if (h.contains("x_g")) {
    out.x_g = nonzero_direction(h["x_g"], "hold.x_g");
  } else {
    Vec3 sum = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      if (out.fingers[i] == 1) sum += contacts[i].n_O.normalized();
    }
    if (!(sum.norm() > 1e-9)) {
      throw InputError("hold.x_g: missing, and finger 1's contact normals give no direction (add \"x_g\")");
    }
    out.x_g = sum.normalized();
  }
  std::vector<Vec3> points;
  if (h.contains("points")) {
    const json& p = h["points"];
    if (!p.is_array()) expected("hold.points", "an array of points [x, y, z]", p);
    for (std::size_t i = 0; i < p.size(); ++i) points.push_back(vec3(p[i], "hold.points[" + std::to_string(i) + "]"));
  }
  if (h.contains("load_point")) {
    out.load_point_O = vec3(h["load_point"], "hold.load_point");
  } else if (!points.empty()) {
    // SPEC §11.3's load point: the farthest from the contacts' triangle, or from the hull of four.
    out.load_point_O = n == 3 ? farthest_point(points, {contacts[0].p_O, contacts[1].p_O, contacts[2].p_O}).p_O
                              : farthest_point_of_four(points, {contacts[0].p_O, contacts[1].p_O, contacts[2].p_O,
                                                                contacts[3].p_O})
                                    .p_O;
  }
  return out;
}

}  // namespace

QualityInput parse_quality_input(std::string_view text, const std::string& source) {
  // The input is 4 levels deep (object, contacts, contact, p; object, hold, points, point). Far deeper nesting is refused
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
  reject_unknown_keys(doc, "", {"mu", "contacts", "bbox", "d_f_max", "cone_edges", "torque_scale", "hold"});

  QualityInput in;
  if (!doc.contains("mu")) throw InputError("mu: missing (expected a friction coefficient > 0)");
  in.settings.mu = positive(doc["mu"], "mu", "a friction coefficient > 0");

  if (!doc.contains("contacts")) throw InputError("contacts: missing (expected an array of 3 or 4 contacts)");
  const json& cs = doc["contacts"];
  if (!cs.is_array() || (cs.size() != 3 && cs.size() != 4)) {
    expected("contacts", "an array of 3 or 4 contacts {\"p\": [x, y, z], \"n\": [x, y, z]}", cs);
  }
  in.contacts.resize(cs.size());
  for (int i = 0; i < static_cast<int>(cs.size()); ++i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    const json& c = cs[static_cast<std::size_t>(i)];
    if (!c.is_object()) expected(where, "an object {\"p\": [x, y, z], \"n\": [x, y, z]}", c);
    reject_unknown_keys(c, where, {"p", "n"});
    if (!c.contains("p")) throw InputError(where + ".p: missing (expected an array of 3 numbers)");
    if (!c.contains("n")) throw InputError(where + ".n: missing (expected an array of 3 numbers)");
    in.contacts[static_cast<std::size_t>(i)].p_O = vec3(c["p"], where + ".p");
    in.contacts[static_cast<std::size_t>(i)].n_O = vec3(c["n"], where + ".n");
  }
  if (in.contacts.size() == 3) {  // zero-length normals
    validate_contacts(in.three());
  } else {
    validate_contacts(in.four());
  }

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
  if (doc.contains("hold")) in.hold = parse_hold(doc["hold"], in.contacts);
  return in;
}

ContactSet QualityInput::three() const {
  FF_ASSERT(contacts.size() == 3, "three contacts");
  return {contacts[0], contacts[1], contacts[2]};
}

ContactSet4 QualityInput::four() const {
  FF_ASSERT(contacts.size() == 4, "four contacts");
  return {contacts[0], contacts[1], contacts[2], contacts[3]};
}

HoldRequest make_hold_request(const QualityInput& in) {
  FF_ASSERT(in.hold.has_value(), "make_hold_request needs the input's hold object");
  const QualityHoldInput& h = *in.hold;
  HoldRequest rq;
  for (std::size_t i = 0; i < in.contacts.size(); ++i) rq.contacts.push_back({in.contacts[i], h.fingers[i], h.torsion});
  rq.x_g = h.x_g;
  rq.mu = in.settings.mu;
  rq.cone_edges = in.settings.cone_edges;
  rq.external = weight_and_load(h.mass_g, h.gravity, h.load_n, h.load_point_O);
  return rq;
}

}  // namespace fingerforge::grasp
