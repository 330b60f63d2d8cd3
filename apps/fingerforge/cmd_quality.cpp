// fingerforge quality FILE|-: the grasp measures of one three-contact set (issue 3, SPEC §5, §6,
// §8). Input and output JSON are documented in docs/quality.md.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace fingerforge::cli {

namespace {

using nlohmann::json;
using nlohmann::ordered_json;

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

struct QualityInput {
  grasp::QualitySettings settings;
  grasp::ContactSet contacts{};
};

QualityInput parse_input(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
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
  if (!cs.is_array() || cs.size() != grasp::kNumContacts) {
    expected("contacts", "an array of 3 contacts {\"p\": [x, y, z], \"n\": [x, y, z]}", cs);
  }
  for (int i = 0; i < grasp::kNumContacts; ++i) {
    const std::string where = "contacts[" + std::to_string(i) + "]";
    const json& c = cs[static_cast<std::size_t>(i)];
    if (!c.is_object()) expected(where, "an object {\"p\": [x, y, z], \"n\": [x, y, z]}", c);
    reject_unknown_keys(c, where, {"p", "n"});
    if (!c.contains("p")) throw InputError(where + ".p: missing (expected an array of 3 numbers)");
    if (!c.contains("n")) throw InputError(where + ".n: missing (expected an array of 3 numbers)");
    in.contacts[static_cast<std::size_t>(i)].p_O = vec3(c["p"], where + ".p");
    in.contacts[static_cast<std::size_t>(i)].n_O = vec3(c["n"], where + ".n");
  }
  grasp::validate_contacts(in.contacts);  // zero-length normals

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
    if (x != std::floor(x) || x < 3.0 || x > 1000.0) expected("cone_edges", what + " (at most 1000)", m);
    in.settings.cone_edges = static_cast<int>(x);
  }
  if (doc.contains("torque_scale")) {
    in.settings.torque_scale = positive(doc["torque_scale"], "torque_scale", "a positive length (mm)");
  }
  return in;
}

std::string read_source(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the file");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw InputError(path + ": cannot read the file");
  return ss.str();
}

// 15 significant digits: every value here is accurate to ~1e-15 relative at best, and the
// paper's 0.75 prints as 0.75 rather than 0.7499999999999999.
double rounded(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return std::strtod(buf, nullptr);
}

ordered_json to_json(const grasp::QualityResult& r) {
  ordered_json out;
  const bool solved = r.lp.status == grasp::LpStatus::optimal;
  out["rank"] = r.rank();
  out["force_closure"] = r.force_closure();
  out["d"] = solved ? ordered_json(rounded(r.lp.d)) : ordered_json(nullptr);
  out["q_fc"] = solved ? ordered_json(rounded(r.q_fc)) : ordered_json(nullptr);
  out["q_com"] = rounded(r.q_com);
  if (r.q_v) out["q_v"] = rounded(*r.q_v);
  out["v"] = rounded(r.v);
  if (r.v_std) out["v_std"] = rounded(*r.v_std);
  if (r.epsilon) out["epsilon"] = rounded(r.epsilon->epsilon);
  out["lp_status"] = std::string(grasp::to_string(r.lp.status));
  return out;
}

struct QualityOptions {
  std::string file;
  std::string lp = "in-house";
};

}  // namespace

void add_quality_command(CLI::App& app) {
  auto opts = std::make_shared<QualityOptions>();
  CLI::App* sub = app.add_subcommand(
      "quality",
      "Grasp measures of three contacts (JSON in, JSON out; docs/quality.md): rank(G), force closure, d*, Q_fc, "
      "Q_com, Q_v, v, v_std, Ferrari-Canny epsilon.");
  sub->add_option("file", opts->file, "Input JSON file, or - for standard input")->required();
  sub->add_option("--lp", opts->lp, "LP solver for Q_fc: in-house (exact, default) or clp (COIN-OR reference)")
      ->check(CLI::IsMember({"in-house", "clp"}));
  sub->callback([opts] {
    const QualityInput in = parse_input(read_source(opts->file), opts->file == "-" ? "<stdin>" : opts->file);
    const grasp::QualityModel model(in.settings);
    const auto backend = grasp::parse_lp_backend(opts->lp);
    grasp::QualityWorkspace workspace(backend.value_or(grasp::LpBackend::in_house));
    grasp::QualityRequest request;
    request.contacts = in.contacts;
    request.with_epsilon = true;
    grasp::QualityResult result;
    (void)grasp::evaluate(model, workspace, request, result);  // the status is printed as lp_status
    if (result.epsilon && result.epsilon->status == grasp::EpsilonStatus::qhull_error) {
      std::fprintf(stderr, "fingerforge: warning: epsilon: Qhull failed, reported as 0\n");
    }
    std::cout << to_json(result).dump(2) << "\n";
  });
}

}  // namespace fingerforge::cli
