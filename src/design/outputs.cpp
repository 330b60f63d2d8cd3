// result.json, the CSV tables mirroring the paper, and the closing summary (issue 4 item 7).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "design/part_json.hpp"
#include "fingerforge/core/design_json.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/sensitivity.hpp"

namespace fingerforge {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using design_detail::vec_json;

// Numbers in the CSVs: 10 significant digits, the same text for the same value.
std::string num(double v) {
  if (v == 0) return "0";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The design's parameters beyond d_f (issue 17 §1): the CSVs' extra columns and result.json's
// "design", only when the job's design space goes beyond d_f, so that a d_f-only run's outputs
// stay byte for byte as they were.
const char* const kDesignColumns = ",offset,tips_1,d_1,tip_depth";
std::string design_cells(const DesignRun& run, const Design& d) {
  if (!run.job.finger.beyond_d_f()) return "";
  return "," + num(d.offset) + "," + std::to_string(d.tips_1) + "," + (d.tips_1 == 2 ? num(d.d_1) : "") + "," +
         num(d.tip_depth);
}
std::string design_header(const DesignRun& run) { return run.job.finger.beyond_d_f() ? kDesignColumns : ""; }

json grasp_json(const DesignRun& run, std::size_t pi, std::size_t di, std::size_t k, std::optional<double> eps,
                const std::optional<QrVariants>& q_r) {
  const SearchResult& r = run.result;
  const PoseOutcome o = r.outcomes.at(pi, di, k);
  const double t = o.theta_at(r.grid.theta_of(k)), y = r.grid.y_o_of(k);
  const auto c = pose_contacts(run.parts[pi], GraspPose{t, y}, finger_shape(run.job.finger, r.designs[di]), o);
  json contacts = json::array();
  for (const Contact& x : c) contacts.push_back({{"p", vec_json(x.p_O)}, {"n", vec_json(x.n_O)}});
  json j{{"theta", t},          {"y_o", y},           {"q_fc", o.m.q_fc}, {"q_com", o.m.q_com},
         {"q_r", o.m.q_r},      {"q_v", o.m.q_v},     {"q_net", o.m.q_net}, {"v", o.m.v},
         {"s", std::vector<double>(o.s.begin(), o.s.begin() + o.n_contacts)}, {"h", o.h}, {"contacts", contacts}};
  j["epsilon"] = eps ? json(*eps) : json(nullptr);
  // grasp_space.theta_solve moved it: "theta" is the solved θ, this the grid's (issue 17 §2).
  if (o.solved_theta) j["theta_grid"] = r.grid.theta_of(k);
  // Q_r both ways (SPEC §6 and §11.4); "q_r" is the one in Q_net.
  if (q_r) j["q_r_variants"] = {{"lines", q_r->lines}, {"contact_check", q_r->contact_check}};
  j["m_g"] = grasp::weight_moment(run.parts[pi].spec.mass_g, y, run.job.quality.gravity);
  if (run.job.method == Method::physical) {  // the hold check (SPEC §11.3); a feasible grasp's F_req is finite
    j["f_req"] = o.m.f_req;
    j["q_hold"] = o.m.q_hold;
  }
  return j;
}

// The grasp a designer takes for part pi on the chosen design: the verified one after
// design --verify, else the best by Q_net.
std::size_t chosen_pose(const DesignRun& run, std::size_t pi) {
  const SearchResult& r = run.result;
  if (run.verification) {
    const VerifiedPart& p = run.verification->chosen_design().parts[pi];
    if (!p.grasps.empty()) return p.grasps[p.chosen].pose;
  }
  return *r.summaries[*r.chosen].parts[pi].best;
}

}  // namespace

StoreRecord store_record(const fs::path& db, const fs::path& out_dir) {
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(fs::absolute(db), ec);
  if (ec) abs = fs::absolute(db).lexically_normal();
  StoreRecord r;
  r.db_absolute = abs.string();
  r.db = r.db_absolute;
  if (!out_dir.empty()) {
    fs::path dir = fs::weakly_canonical(fs::absolute(out_dir), ec);
    if (ec) dir = fs::absolute(out_dir).lexically_normal();
    const fs::path rel = abs.lexically_relative(dir);
    if (!rel.empty() && *rel.begin() != ".." && rel.is_relative()) r.db = rel.generic_string();
  }
  return r;
}

namespace {

// optimiser: nlopt (issue 17 §3, docs/result-json.md): the settings and every evaluated design in
// the order the optimiser asked for it, with its objective and the best so far.
json optimiser_json(const DesignRun& run) {
  const OptimiserSettings& o = run.job.optimiser;
  const OptimiserTrace& t = *run.optimiser;
  json ev = json::array();
  double best = -std::numeric_limits<double>::infinity();
  for (const OptimiserEvaluation& e : t.evaluations) {
    best = std::max(best, e.objective);
    ev.push_back({{"design", design_to_json(e.design)},
                  {"stage", e.stage},
                  {"fs", e.score.feasible_for_set ? json(e.score.score) : json(nullptr)},
                  {"feasible_parts", e.score.feasible_parts},
                  {"progress", e.score.progress},
                  {"objective", e.objective},
                  {"best_objective", best}});
  }
  json params = json::array();
  for (const double t1 : run.job.finger.tips_1.values) {
    for (const ContinuousParameter& p : continuous_parameters(run.job.finger, static_cast<int>(t1))) {
      params.push_back({{"tips_1", static_cast<int>(t1)}, {"name", p.name}, {"from", p.lo}, {"to", p.hi}});
    }
  }
  return {{"method", o.method},
          {"algorithm", o.algorithm},
          {"polish", o.polish},
          {"max_evaluations", o.max_evaluations},
          {"seed", o.seed},
          {"on_steps", o.effective_on_steps()},
          {"resolution", o.effective_on_steps() ? json(nullptr) : json(kDesignResolution)},
          {"parameters", params},
          {"grid_designs", design_space_size(run.job.finger)},
          {"evaluations", t.evaluations.size()},
          {"requests", t.requests},
          {"notes", t.notes},
          {"trace", ev}};
}

}  // namespace

json result_json(const DesignRun& run) {
  const SearchResult& r = run.result;
  json j;
  j["version"] = kVersion;
  json parts = json::array();
  for (const PreparedPart& p : run.parts) {
    json e = design_detail::part_numbers_json(p);
    json w = json::array();
    for (const Warning& x : p.part.warnings) w.push_back({{"code", x.code}, {"message", x.message}});
    e["warnings"] = w;
    parts.push_back(e);
  }
  j["parts"] = parts;
  json designs = json::array();
  for (std::size_t di = 0; di < r.summaries.size(); ++di) {
    const DesignSummary& ds = r.summaries[di];
    json dp = json::array();
    for (std::size_t pi = 0; pi < ds.parts.size(); ++pi) {
      const PartDesignSummary& s = ds.parts[pi];
      json e{{"name", run.parts[pi].spec.name}, {"feasible_count", s.feasible}};
      json rej;
      for (const Check c : method_checks(run.job.method)) rej[check_name(c)] = at(s.rejected, c);
      e["rejected"] = rej;
      e["best"] = s.best ? grasp_json(run, pi, di, *s.best, s.best_epsilon, s.best_q_r) : json(nullptr);
      e["worst"] = s.worst ? grasp_json(run, pi, di, *s.worst, std::nullopt, s.worst_q_r) : json(nullptr);
      dp.push_back(e);
    }
    json d{{"d_f", ds.design.d_f}, {"feasible_for_set", ds.feasible_for_set}, {"parts", dp}};
    if (run.job.finger.beyond_d_f()) d["design"] = design_to_json(ds.design);
    d["fs"] = ds.feasible_for_set ? json(ds.score) : json(nullptr);
    d["why_infeasible"] = ds.why_infeasible.empty() ? json(nullptr) : json(ds.why_infeasible);
    designs.push_back(d);
  }
  j["designs"] = designs;
  if (run.optimiser) j["optimiser"] = optimiser_json(run);
  if (r.chosen) {
    j["chosen"] = {{"d_f", r.designs[*r.chosen].d_f}, {"fs", r.summaries[*r.chosen].score}};
    if (run.job.finger.beyond_d_f()) j["chosen"]["design"] = design_to_json(r.designs[*r.chosen]);
    // design --verify: the chosen design is the verified one; both choices are in "verify".
    if (run.verification) {
      j["chosen"]["by"] = "verify";
      j["verify"] = verification_json(*run.verification);
    }
    j["why_none"] = nullptr;
    json cmp = json::array();
    for (std::size_t pi = 0; pi < r.comparison.parts.size(); ++pi) {
      auto rows = [](const std::vector<RankedGrasp>& v) {
        json a = json::array();
        for (const RankedGrasp& g : v) {
          a.push_back({{"theta", g.theta}, {"y_o", g.y_o}, {"q_net", g.q_net}, {"epsilon", g.epsilon}, {"m_g", g.m_g}});
        }
        return a;
      };
      cmp.push_back({{"name", run.parts[pi].spec.name},
                     {"by_q_net", rows(r.comparison.parts[pi].by_q_net)},
                     {"by_epsilon", rows(r.comparison.parts[pi].by_epsilon)}});
    }
    j["comparison"] = {{"parts", cmp},
                       {"mean_m_g_q_net", r.comparison.mean_m_g_q_net},
                       {"mean_m_g_epsilon", r.comparison.mean_m_g_epsilon}};
  } else {
    j["chosen"] = nullptr;
    j["why_none"] = r.why_none;
    j["comparison"] = nullptr;
  }
  {
    std::vector<std::string> names;
    for (const PreparedPart& p : run.parts) names.push_back(p.spec.name);
    j["sensitivity"] = sensitivity_json(weight_sensitivity(r, run.job.quality.weights.effective(run.job.method)), r, names);
  }
  j["grid"] = {{"theta", r.grid.theta.size()}, {"y_o", r.grid.y_o.size()}, {"designs", r.designs.size()}};
  j["settings"] = job_settings_json(run.job);
  const StoreRecord db = store_record(run.db_path, run.out_dir);
  j["provenance"] = {{"version", kVersion},     {"git_revision", kGitRevision}, {"run_id", run.run_id},
                     {"started", run.started},   {"seed", run.job.quality.seed},
                     {"db", db.db},              {"db_absolute", db.db_absolute},
                     {"computed_rows", run.computed_rows}, {"reused_rows", run.reused_rows}};
  // Only when there were any, so that a run without keeps the result.json it always had.
  if (r.stats.lp_numerical_trouble > 0) j["provenance"]["lp_numerical_trouble"] = r.stats.lp_numerical_trouble;
  return j;
}

void write_tables(const DesignRun& run, const fs::path& dir) {
  const SearchResult& r = run.result;
  const std::size_t np = run.parts.size();
  // Table 4: feasible grasps per design and part, with the rejections by check.
  {
    std::ostringstream f;
    const std::vector<Check> checks = method_checks(run.job.method);
    f << "d_f" << design_header(run) << ",part,feasible";
    for (const Check c : checks) f << "," << check_name(c);
    f << "\n";
    for (const DesignSummary& ds : r.summaries) {
      for (std::size_t pi = 0; pi < np; ++pi) {
        const PartDesignSummary& s = ds.parts[pi];
        f << num(ds.design.d_f) << design_cells(run, ds.design) << "," << csv_text(run.parts[pi].spec.name) << ","
          << s.feasible;
        for (const Check c : checks) f << "," << at(s.rejected, c);
        f << "\n";
      }
    }
    write_file(dir / "feasible_counts.csv", f.str());
  }
  const bool physical = run.job.method == Method::physical;
  auto grasp_row = [&](std::ostringstream& f, std::size_t pi, std::size_t di, std::size_t k, std::optional<double> eps) {
    const PoseOutcome o = r.outcomes.at(pi, di, k);
    const double y = r.grid.y_o_of(k);
    f << num(o.theta_at(r.grid.theta_of(k))) << "," << num(y) << "," << num(o.m.q_fc) << "," << num(o.m.q_com) << ","
      << num(o.m.q_r) << "," << num(o.m.q_v) << "," << num(o.m.q_net) << "," << (eps ? num(*eps) : "") << ","
      << num(grasp::weight_moment(run.parts[pi].spec.mass_g, y, run.job.quality.gravity));
    if (physical) f << "," << num(o.m.f_req) << "," << num(o.m.q_hold);
  };
  // Tables 5–7: the best and the worst feasible grasp per design and part.
  {
    std::ostringstream f;
    f << "d_f" << design_header(run) << ",part,grasp,theta,y_o,q_fc,q_com,q_r,q_v,q_net,epsilon,m_g"
      << (physical ? ",f_req,q_hold" : "") << "\n";
    for (std::size_t di = 0; di < r.summaries.size(); ++di) {
      const DesignSummary& ds = r.summaries[di];
      for (std::size_t pi = 0; pi < np; ++pi) {
        const PartDesignSummary& s = ds.parts[pi];
        if (!s.best) continue;
        const std::string d = num(ds.design.d_f) + design_cells(run, ds.design);
        f << d << "," << csv_text(run.parts[pi].spec.name) << ",best,";
        grasp_row(f, pi, di, *s.best, s.best_epsilon);
        f << "\n" << d << "," << csv_text(run.parts[pi].spec.name) << ",worst,";
        grasp_row(f, pi, di, *s.worst, std::nullopt);
        f << "\n";
      }
    }
    write_file(dir / "best_worst.csv", f.str());
  }
  // Tables 10–11: FS per design with each part's best Q_net.
  {
    std::ostringstream f;
    f << "d_f" << design_header(run) << ",feasible_for_set,fs";
    for (const PreparedPart& p : run.parts) f << ",q_net_" << csv_text(p.spec.name);
    f << "\n";
    for (std::size_t di = 0; di < r.summaries.size(); ++di) {
      const DesignSummary& ds = r.summaries[di];
      f << num(ds.design.d_f) << design_cells(run, ds.design) << "," << (ds.feasible_for_set ? "yes" : "no") << "," << (ds.feasible_for_set ? num(ds.score) : "");
      for (std::size_t pi = 0; pi < np; ++pi) {
        const auto& b = ds.parts[pi].best;
        f << "," << (b ? num(r.outcomes.at(pi, di, *b).m.q_net) : "");
      }
      f << "\n";
    }
    write_file(dir / "fingertip_scores.csv", f.str());
  }
  // Table 12: the chosen design's grasps, with their contacts.
  {
    std::ostringstream f;
    // The chosen design's contacts in tip order: p1 (finger 1), p2, p3 (finger 2); a 2 + 2 finger's
    // p1, p2 (finger 1) and p3, p4 (finger 2).
    f << "part,theta,y_o,q_fc,q_com,q_r,q_v,q_net,epsilon,m_g" << (physical ? ",f_req,q_hold" : "")
      << ",p1_x,p1_y,p1_z,p2_x,p2_y,p2_z,p3_x,p3_y,p3_z"
      << (r.chosen && r.designs[*r.chosen].tips_1 == 2 ? ",p4_x,p4_y,p4_z" : "") << "\n";
    if (r.chosen) {
      const std::size_t di = *r.chosen;
      for (std::size_t pi = 0; pi < np; ++pi) {
        const PartDesignSummary& s = r.summaries[di].parts[pi];
        const std::size_t k = chosen_pose(run, pi);
        f << csv_text(run.parts[pi].spec.name) << ",";
        // ε is known for the analytic best only.
        grasp_row(f, pi, di, k, k == *s.best ? s.best_epsilon : std::nullopt);
        const PoseOutcome o = r.outcomes.at(pi, di, k);
        const auto c = pose_contacts(run.parts[pi], pose_of(r.grid, k, o), finger_shape(run.job.finger, r.designs[di]), o);
        for (const Contact& x : c) f << "," << num(x.p_O.x()) << "," << num(x.p_O.y()) << "," << num(x.p_O.z());
        f << "\n";
      }
    }
    write_file(dir / "chosen_grasps.csv", f.str());
  }
  // Table 13: Q_net vs ε top three with M_G, and the means.
  {
    std::ostringstream f;
    f << "part,method,rank,theta,y_o,q_net,epsilon,m_g\n";
    for (std::size_t pi = 0; pi < r.comparison.parts.size(); ++pi) {
      const PartComparison& pc = r.comparison.parts[pi];
      for (const auto& [method, rows] : {std::pair{"q_net", &pc.by_q_net}, std::pair{"epsilon", &pc.by_epsilon}}) {
        for (std::size_t i = 0; i < rows->size(); ++i) {
          const RankedGrasp& g = (*rows)[i];
          f << csv_text(run.parts[pi].spec.name) << "," << method << "," << i + 1 << "," << num(g.theta) << ","
            << num(g.y_o) << "," << num(g.q_net) << "," << num(g.epsilon) << "," << num(g.m_g) << "\n";
        }
      }
    }
    if (r.chosen) {
      f << "mean,q_net,,,,,," << num(r.comparison.mean_m_g_q_net) << "\n";
      f << "mean,epsilon,,,,,," << num(r.comparison.mean_m_g_epsilon) << "\n";
    }
    write_file(dir / "epsilon_comparison.csv", f.str());
  }
}

namespace {

std::string count(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The figure files `fingerforge report` writes into figures/ (core is_report_figure_file, which
// the report's own clean-up uses too).
bool report_figure_file(const fs::path& p) { return is_report_figure_file(p.filename().string()); }

// Characters, not bytes, so that a name in UTF-8 lines up too.
std::size_t text_width(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

bool finger_file(const fs::path& p) {
  const std::string n = p.filename().string();
  if (n == "preview.png" || n == "fingers.json") return true;
  for (const char* stem : {"finger1", "finger2"}) {
    for (const char* ext : {".step", ".stl", ".3mf"}) {
      if (n == std::string(stem) + ext) return true;
    }
  }
  return false;
}

bool robot_file(const fs::path& p) {
  const std::string n = p.filename().string();
  return n == "hand.urdf" || n == "hand.xml" || n == "grasps.json";
}
bool robot_mesh_file(const fs::path& p) {
  const std::string n = p.filename().string();
  return n == "finger1.stl" || n == "finger2.stl";
}

// Removes dir's files that `ours` accepts, then dir itself if that left it empty: true when
// anything was removed.
bool remove_our_files(const fs::path& dir, bool (*ours)(const fs::path&)) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return false;
  bool removed = false;
  std::vector<fs::path> victims;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && ours(e.path())) victims.push_back(e.path());
  }
  for (const fs::path& p : victims) removed |= fs::remove(p, ec);
  if (fs::is_empty(dir, ec) && !ec) removed |= fs::remove(dir, ec);
  return removed;
}

bool remove_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && fs::remove(p, ec);
}

}  // namespace

bool remove_robot_files(const fs::path& robot_dir) {
  bool gone = remove_our_files(robot_dir / "meshes", robot_mesh_file);
  gone |= remove_our_files(robot_dir, robot_file);
  return gone;
}

std::vector<std::string> remove_previous_outputs(const fs::path& out_dir, const RunOutputs& writes) {
  std::vector<std::string> removed;
  // The robot folder inside fingers/ first, so that fingers/ can go when nothing else is left.
  const bool robot_gone = !(writes.fingers && writes.robot) && remove_robot_files(out_dir / "fingers" / "robot");
  if (!writes.fingers && remove_our_files(out_dir / "fingers", finger_file)) {
    removed.push_back("fingers/");
  } else if (robot_gone) {
    removed.push_back("fingers/robot/");
  }
  if (!writes.report) {
    if (remove_file(out_dir / "report.html")) removed.push_back("report.html");
    if (remove_our_files(out_dir / "figures", report_figure_file)) removed.push_back("figures/");
  }
  if (!writes.validation && remove_file(out_dir / "validation.json")) removed.push_back("validation.json");
  if (!writes.verification && remove_file(out_dir / "verify.json")) removed.push_back("verify.json");
  return removed;
}

std::string removed_outputs_line(const std::vector<std::string>& removed) {
  if (removed.empty()) return "";
  std::string list;
  for (std::size_t i = 0; i < removed.size(); ++i) {
    if (i > 0) list += i + 1 == removed.size() ? " and " : ", ";
    list += removed[i];
  }
  const char* why = removed.size() == 1 ? "this run does not write it" : removed.size() == 2 ? "this run writes neither"
                                                                                            : "this run writes none of them";
  return "removed the previous run's " + list + " (" + why + ")";
}

namespace {

// A line only when the LP reported numerical trouble (grasp/lp.hpp): those poses were rejected
// by force closure, and the run says how many solves it was.
std::string numerical_trouble_line(const SearchStats& st) {
  if (st.lp_numerical_trouble == 0) return "";
  return "note: " + count(st.lp_numerical_trouble, "LP solve", "LP solves") +
         " ended in numerical trouble; those poses count as rejected by force closure\n";
}

}  // namespace

std::string summary_text(const DesignRun& run) {
  const SearchResult& r = run.result;
  std::ostringstream s;
  char buf[256];
  if (!r.chosen) {
    s << "no fingertip design grasps every part: " << r.why_none << "\n" << numerical_trouble_line(r.stats);
    return s.str();
  }
  const std::size_t di = *r.chosen;
  std::snprintf(buf, sizeof buf, "chosen design: %s, fingertip score FS = %.4f (%s, %s, %s each)\n",
                design_label(r.designs[di], run.job.finger).c_str(), r.summaries[di].score, count(run.parts.size(), "part", "parts").c_str(),
                count(r.designs.size(), "design", "designs").c_str(), count(r.grid.size(), "pose", "poses").c_str());
  s << buf;
  if (run.optimiser) {  // optimiser: nlopt: what it evaluated, against the grid it stands for
    std::snprintf(buf, sizeof buf, "  found by nlopt %s + %s: %s evaluated of a grid of %.0f\n",
                  run.job.optimiser.algorithm.c_str(), run.job.optimiser.polish.c_str(),
                  count(run.optimiser->evaluations.size(), "design", "designs").c_str(),
                  design_space_size(run.job.finger));
    s << buf;
  }
  if (run.verification) {  // design --verify chose it; the grasps below are the verified ones
    const Verification& v = *run.verification;
    const VerifiedDesign& c = v.chosen_design();
    std::snprintf(buf, sizeof buf, "  verified in physics: %d of %s held by a simulated grasp", c.parts_held,
                  count(c.parts.size(), "part", "parts").c_str());
    s << buf;
    if (v.analytic != v.chosen) {
      std::snprintf(buf, sizeof buf, " (the analytic choice was %s, FS = %.4f)",
                    design_label(r.designs[v.analytic], run.job.finger).c_str(), r.summaries[v.analytic].score);
      s << buf;
    }
    s << "\n";
  }
  std::size_t width = 12;
  for (const PreparedPart& p : run.parts) width = std::max(width, text_width(p.spec.name));
  for (std::size_t pi = 0; pi < run.parts.size(); ++pi) {
    const PartDesignSummary& ps = r.summaries[di].parts[pi];
    const std::size_t k = chosen_pose(run, pi);
    const PoseOutcome o = r.outcomes.at(pi, di, k);
    std::snprintf(buf, sizeof buf,
                  "theta = %.2f rad, y_o = %+g mm: Q_net %.3f (Q_fc %.3f, Q_com %.3f, Q_r %.2f, Q_v %.3f); %s\n",
                  o.theta_at(r.grid.theta_of(k)), r.grid.y_o_of(k), o.m.q_net, o.m.q_fc, o.m.q_com, o.m.q_r, o.m.q_v,
                  count(ps.feasible, "feasible grasp", "feasible grasps").c_str());
    std::string line = buf;
    if (run.job.method == Method::physical) {  // SPEC §11.3: the least grip force that holds it
      std::snprintf(buf, sizeof buf, "; held from %.1f N per finger", o.m.f_req);
      line.insert(line.find("); ") + 1, buf);
    }
    if (run.verification) {
      const VerifiedPart& vp = run.verification->chosen_design().parts[pi];
      line.pop_back();
      if (!vp.skipped.empty()) {
        line += "; not simulated: " + vp.skipped;
      } else if (vp.held) {
        line += "; held in the trial";
      } else {
        const std::string& phase = vp.grasps.empty() ? std::string() : vp.grasps[vp.chosen].failed_phase;
        line += "; no simulated grasp held (failed in " + (phase.empty() ? std::string("?") : phase) + ")";
      }
      line += "\n";
    }
    const std::string& name = run.parts[pi].spec.name;
    s << "  " << name << std::string(width - text_width(name) + 1, ' ') << line;
  }
  s << numerical_trouble_line(r.stats);
  return s.str();
}

}  // namespace fingerforge
