// fingerforge quality FILE|-: the grasp measures of one three-contact set (issue 3, SPEC §5, §6,
// §8). Input and output JSON are documented in docs/quality.md.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/grasp/quality.hpp"
#include "fingerforge/grasp/quality_input.hpp"

namespace fingerforge::cli {

namespace {

using nlohmann::ordered_json;

std::string read_source(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  return read_file(path, "a quality input file (JSON)");
}

// 15 significant digits: every value here is accurate to ~1e-15 relative at best, and the
// paper's 0.75 prints as 0.75 rather than 0.7499999999999999.
double rounded(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return std::strtod(buf, nullptr);
}

template <class Result>
ordered_json to_json(const Result& r) {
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

ordered_json vec_json(const Vec3& v) { return ordered_json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())}); }

// The hold LP's answer (docs/quality.md "Hold (SPEC §11.3)").
ordered_json hold_json(const grasp::HoldResult& r, double grip_force) {
  ordered_json out;
  const bool solved = r.status == grasp::LpStatus::optimal;
  out["status"] = std::string(grasp::to_string(r.status));
  out["f_req"] = solved ? ordered_json(rounded(r.f_req)) : ordered_json(nullptr);
  out["q_hold"] = rounded(solved ? grasp::q_hold(r.f_req, grip_force) : 0.0);
  ordered_json forces = ordered_json::array();
  for (const Vec3& f : r.forces) forces.push_back(solved ? vec_json(f) : ordered_json(nullptr));
  out["forces"] = forces;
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
      "Grasp measures of three (or four) contacts (JSON in, JSON out; docs/quality.md): rank(G), force closure, d*, Q_fc, "
      "Q_com, Q_v, v, v_std, Ferrari-Canny epsilon; with \"hold\", the least grip force F_req and Q_hold.");
  sub->add_option("file", opts->file, "Input JSON file, or - for standard input")->required();
  sub->add_option("--lp", opts->lp, "LP solver for Q_fc and the hold LP: in-house (default) or clp (COIN-OR reference)")
      ->check(CLI::IsMember({"in-house", "clp"}));
  sub->callback([opts] {
    const grasp::QualityInput in = grasp::parse_quality_input(read_source(opts->file), opts->file == "-" ? "<stdin>" : opts->file);
    const grasp::QualityModel model(in.settings);
    const auto backend = grasp::parse_lp_backend(opts->lp);
    grasp::QualityWorkspace workspace(backend.value_or(grasp::LpBackend::in_house));
    // Three contacts, or four (a 2 + 2 finger, issue 17 §1): the same measures and keys.
    auto measure = [&](auto request, auto result) {
      request.with_epsilon = true;
      (void)grasp::evaluate(model, workspace, request, result);  // the status is printed as lp_status
      if (result.epsilon && result.epsilon->status == grasp::EpsilonStatus::qhull_error) {
        std::fprintf(stderr, "fingerforge: warning: epsilon: Qhull failed, reported as 0\n");
      }
      return to_json(result);
    };
    ordered_json out;
    if (in.contacts.size() == 3) {
      grasp::QualityRequest request;
      request.contacts = in.three();
      out = measure(request, grasp::QualityResult{});
    } else {
      grasp::QualityRequest4 request;
      request.contacts = in.four();
      out = measure(request, grasp::QualityResult4{});
    }
    if (in.hold) {
      const grasp::HoldRequest hold_request = grasp::make_hold_request(in);
      const auto hold_solver = grasp::make_hold_solver(backend.value_or(grasp::LpBackend::in_house));
      grasp::HoldResult hold;
      (void)hold_solver->solve(hold_request, hold);  // the status is printed
      out["hold"] = hold_json(hold, in.hold->grip_force);
      out["hold"]["load_point"] = vec_json(in.hold->load_point_O);
      if (in.hold->tip_stiffness) {  // the close's split (docs/quality.md "Hold")
        grasp::CloseHoldResult close;
        (void)grasp::hold_after_close(*hold_solver, hold_request, *in.hold->tip_stiffness, close);
        ordered_json c = hold_json(close.hold, in.hold->grip_force);
        c["tip_gap_mm"] = ordered_json::array({rounded(close.gap_mm[0]), rounded(close.gap_mm[1])});
        c["far_tip_bears"] = ordered_json::array({close.far_tip_bears[0], close.far_tip_bears[1]});
        out["hold"]["close"] = c;
      }
    }
    std::cout << out.dump(2) << "\n";
  });
}

}  // namespace fingerforge::cli
