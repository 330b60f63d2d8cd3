// Reading a run back from the results store for the report (issue 5 item 1).
#include "fingerforge/report/data.hpp"

#include <cmath>
#include <limits>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "fingerforge/core/design_json.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/fields_json.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/core/settings.hpp"

namespace fingerforge::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Vec3 vec3(const json& j) { return Vec3(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()); }

std::optional<double> opt_num(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  return it->get<double>();
}

GraspRecord grasp(const json& j) {
  GraspRecord g;
  g.theta = j.at("theta").get<double>();
  g.y_o = j.at("y_o").get<double>();
  g.q_fc = j.at("q_fc").get<double>();
  g.q_com = j.at("q_com").get<double>();
  g.q_r = j.at("q_r").get<double>();
  g.q_v = j.at("q_v").get<double>();
  g.q_net = j.at("q_net").get<double>();
  g.v = j.value("v", 0.0);
  g.h = j.value("h", 0.0);
  g.m_g = j.value("m_g", 0.0);
  g.epsilon = opt_num(j, "epsilon");
  g.f_req = opt_num(j, "f_req");
  g.q_hold = opt_num(j, "q_hold");
  const json& s = j.at("s");
  const json& c = j.at("contacts");
  g.n_contacts = s.size() == 4 && c.size() == 4 ? 4 : 3;
  for (std::size_t i = 0; i < g.n_contacts; ++i) g.s[i] = s.at(i).get<double>();
  for (std::size_t i = 0; i < g.n_contacts; ++i) {
    g.contacts[i].p_O = vec3(c.at(i).at("p"));
    g.contacts[i].n_O = vec3(c.at(i).at("n"));
  }
  return g;
}

// A design entry of result.json (a design, "chosen", a sensitivity variant's "chosen"): its
// "design" when the run searched beyond d_f, else d_f with the run's one value of the rest.
Design design_of_entry(const json& e, const FingerSettings& finger) {
  const double d_f = e.at("d_f").get<double>();
  const auto it = e.find("design");
  if (it == e.end() || !it->is_object()) return design_of(finger, d_f);
  Design p = design_from_json(*it, "design");
  p.d_f = d_f;
  return p;
}

Weights weights(const json& j) {
  Weights w;
  fields_from_json(j, w, "weights");
  return w;
}

// A value as the settings table shows it: numbers with up to 10 significant digits.
std::string value_text(const json& v) {
  if (v.is_null()) return "not set";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) {
    char b[40];
    std::snprintf(b, sizeof b, "%.10g", v.get<double>());
    return b;
  }
  if (v.is_string()) return v.get<std::string>();
  if (v.is_array()) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + value_text(v[i]);
    return s;
  }
  return v.dump();
}

void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (prefix.empty() && it.key() == "parts") continue;  // shown as the parts table
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
    return;
  }
  out.emplace_back(prefix, value_text(j));
}

// The part's file as the job named it: relative to the job's folder when inside it.
std::string job_relative(const std::string& file, const std::string& job_path) {
  if (job_path.empty()) return file;
  const fs::path base = fs::path(job_path).parent_path();
  const fs::path rel = fs::path(file).lexically_relative(base);
  if (rel.empty() || *rel.begin() == "..") return file;
  return rel.generic_string();
}

// The job settings the report draws with, read through the settings' field lists
// (core/fields_json.hpp): a key a run stored before it existed reads as its default.
void read_settings(const json& settings, ReportData& d) {
  GraspSpaceSettings grasp_space;
  fields_from_json(settings.at("grasp_space"), grasp_space, "settings.grasp_space");
  d.theta = grasp_space.theta.values();
  d.y_o = grasp_space.y_o.values();
  QualitySettings quality;
  fields_from_json(settings.at("quality"), quality, "settings.quality");
  d.weights = quality.weights.effective(settings.value("method", std::string("paper")) == "physical" ? Method::physical
                                                                                                    : Method::paper);
  d.gravity = quality.gravity;
  if (settings.value("method", std::string("paper")) == "physical") d.checks = method_checks(Method::physical);
  FingerSettings finger;
  fields_from_json(settings.at("finger"), finger, "settings.finger");
  d.finger.tip_depth = finger.tip_depth.values.empty() ? 3.0 : finger.tip_depth.front();
  d.finger.tip_radius = finger.shape.tip_radius;
  d.finger.base_length = finger.shape.base_length;
  d.finger.base_width = finger.shape.base_width;
  d.finger_settings = finger;
  flatten(settings, "", d.settings);
}


// Parts: the store's records (section, warnings, pose rows) in job order, with the run's numbers.
void read_parts(const store::ResultsStore& db, std::int64_t run_id, const json& r, ReportData& d) {
  const std::string where = db.path().string();
  const json& settings = r.at("settings");
  const std::vector<std::int64_t> ids = db.run_parts(run_id);
  const json& parts = r.at("parts");
  if (ids.size() != parts.size()) {
    throw InputError(where + ": run " + std::to_string(run_id) + " lists " + std::to_string(ids.size()) +
                     " parts in run_parts but " + std::to_string(parts.size()) + " in its result");
  }
  const json& designs = r.at("designs");
  std::map<std::pair<std::string, std::int64_t>, std::size_t> design_of;  // (design key, d_q)
  for (std::size_t i = 0; i < designs.size(); ++i) {
    const Design p = design_of_entry(designs[i], d.finger_settings);
    design_of.emplace(std::pair(design_key(p, d.finger_settings), quantize6(p.d_f)), i);
  }
  const store::GridIndex grid(d.theta, d.y_o);
  for (std::size_t pi = 0; pi < ids.size(); ++pi) {
    const auto rec = db.part(ids[pi]);
    if (!rec) throw InputError(where + ": part " + std::to_string(ids[pi]) + " of run " + std::to_string(run_id) + " is missing");
    const json& pj = parts.at(pi);
    PartData p;
    p.name = rec->name;
    p.file = job_relative(pj.value("file", rec->file), d.run.job_path);
    p.mass_g = pj.at("mass").get<double>();
    p.friction = pj.at("friction").get<double>();
    p.volume = pj.value("volume", 0.0);
    p.z_top = pj.at("z_top").get<double>();
    p.z_c = pj.at("z_c").get<double>();
    p.bbox_min = vec3(pj.at("bbox").at("min"));
    p.bbox_max = vec3(pj.at("bbox").at("max"));
    p.v_std = opt_num(pj, "v_std");
    if (const auto sp = settings.find("parts"); sp != settings.end() && sp->is_array() && pi < sp->size()) {
      const json& js = sp->at(pi);
      p.units = js.value("units", "");
      p.up = js.value("up", "");
      p.scale = js.value("scale", 1.0);  // written only when not 1
      if (const auto r = js.find("rotate_deg"); r != js.end() && r->is_array() && r->size() == 3) p.rotate_deg = vec3(*r);
    }
    const json w = rec->warnings_json.empty() ? json::array() : json::parse(rec->warnings_json);
    for (const json& x : w) p.warnings.push_back({x.value("code", ""), x.value("message", "")});
    for (std::size_t k = 0; k + 3 < rec->section.size(); k += 4) {
      p.section.push_back({rec->section[k], rec->section[k + 1], rec->section[k + 2], rec->section[k + 3]});
    }
    p.poses.assign(designs.size(), std::vector<PoseCell>(d.pose_count()));
    // Block by block (a check per pose, whole rows for the feasible ones): a row per pose of
    // a large grid would cost ~250 bytes a pose here.
    for (const auto& [key, di] : design_of) {
      for (const store::PoseBlock& b : db.blocks(ids[pi], key.first, key.second, std::numeric_limits<std::int64_t>::min(),
                                                 std::numeric_limits<std::int64_t>::max())) {
        std::size_t rich = 0;
        grid.for_each_pose(b, [&](std::size_t i, std::size_t k) {  // another job's grid: skipped
          const double q_net = store::keeps_outcome(b.check[i]) ? b.rich[rich++].m.q_net : 0.0;
          if (k == store::GridIndex::npos) return;
          PoseCell& cell = p.poses[di][k];
          cell.present = true;
          cell.check = b.check[i];
          cell.q_net = q_net;
        });
      }
    }
    d.parts.push_back(std::move(p));
  }
}

void read_designs(const json& r, ReportData& d) {
  const json& designs = r.at("designs");
  for (const json& dj : designs) {
    DesignRecord dr;
    dr.d_f = dj.at("d_f").get<double>();
    dr.params = design_of_entry(dj, d.finger_settings);
    dr.stem = design_stem(dr.params, d.finger_settings);
    dr.label = design_label(dr.params, d.finger_settings);
    dr.feasible_for_set = dj.at("feasible_for_set").get<bool>();
    dr.score = opt_num(dj, "fs");
    if (const auto w = dj.find("why_infeasible"); w != dj.end() && w->is_string()) dr.why_infeasible = *w;
    for (const json& pj : dj.at("parts")) {
      PartDesignRecord pr;
      pr.feasible = pj.at("feasible_count").get<std::size_t>();
      const json& rej = pj.at("rejected");
      for (int c = 1; c < kNumChecks; ++c) {
        pr.rejected[c] = rej.value(check_name(static_cast<Check>(c)), std::size_t{0});
      }
      if (!pj.at("best").is_null()) pr.best = grasp(pj.at("best"));
      if (!pj.at("worst").is_null()) pr.worst = grasp(pj.at("worst"));
      dr.parts.push_back(std::move(pr));
    }
    d.designs.push_back(std::move(dr));
  }
  if (const json& c = r.at("chosen"); !c.is_null()) {
    const Design chosen = design_of_entry(c, d.finger_settings);
    for (std::size_t i = 0; i < d.designs.size(); ++i) {
      if (d.designs[i].params == chosen) d.chosen = i;
    }
  }
  if (const auto w = r.find("why_none"); w != r.end() && w->is_string()) d.why_none = *w;
}

void read_comparison(const json& r, ReportData& d) {
  if (const auto c = r.find("comparison"); c != r.end() && !c->is_null()) {
    ComparisonData cd;
    const auto rows = [](const json& a) {
      std::vector<RankedRow> v;
      for (const json& x : a) {
        v.push_back({x.at("theta").get<double>(), x.at("y_o").get<double>(), x.at("q_net").get<double>(),
                     x.at("epsilon").get<double>(), x.at("m_g").get<double>()});
      }
      return v;
    };
    for (const json& pc : c->at("parts")) cd.parts.push_back({rows(pc.at("by_q_net")), rows(pc.at("by_epsilon"))});
    cd.mean_m_g_q_net = c->at("mean_m_g_q_net").get<double>();
    cd.mean_m_g_epsilon = c->at("mean_m_g_epsilon").get<double>();
    d.comparison = std::move(cd);
  }
}

void read_optimiser(const json& r, ReportData& d) {
  const auto o = r.find("optimiser");
  if (o == r.end() || o->is_null()) return;
  OptimiserData od;
  od.algorithm = o->at("algorithm").get<std::string>();
  od.polish = o->at("polish").get<std::string>();
  od.max_evaluations = o->at("max_evaluations").get<int>();
  od.grid_designs = o->at("grid_designs").get<double>();
  for (const json& t : o->at("trace")) {
    const json& dj = t.at("design");
    OptimiserEvaluationRecord e;
    e.design = design_of_entry(json{{"d_f", dj.at("d_f")}, {"design", dj}}, d.finger_settings);
    e.fs = opt_num(t, "fs");
    e.objective = t.at("objective").get<double>();
    e.stage = t.at("stage").get<std::string>();
    od.trace.push_back(std::move(e));
  }
  d.optimiser = std::move(od);
}

void read_sensitivity(const json& r, ReportData& d) {
  if (const auto s = r.find("sensitivity"); s != r.end() && !s->is_null()) {
    SensitivityData sd;
    sd.step = s->at("step").get<double>();
    sd.base = weights(s->at("base"));
    for (const json& v : s->at("variants")) {
      SensitivityVariantRecord vr;
      vr.weight = v.at("weight").get<std::string>();
      vr.delta = v.at("delta").get<double>();
      vr.weights = weights(v.at("weights"));
      for (const json& f : v.at("fs")) vr.score.push_back(f.is_null() ? std::nullopt : std::optional<double>(f.get<double>()));
      if (const json& c = v.at("chosen"); !c.is_null()) {
        const Design cd = design_of_entry(c, d.finger_settings);
        for (std::size_t i = 0; i < d.designs.size(); ++i) {
          if (d.designs[i].params == cd) vr.chosen = i;
        }
      }
      for (const json& pj : v.at("parts")) {
        vr.parts.push_back({pj.at("theta").get<double>(), pj.at("y_o").get<double>(), pj.at("q_net").get<double>(),
                            pj.at("moved").get<bool>()});
      }
      sd.variants.push_back(std::move(vr));
    }
    for (const json& k : s->at("skipped")) {
      sd.skipped.push_back({k.at("weight").get<std::string>(), k.at("delta").get<double>(),
                            k.at("reason").get<std::string>()});
    }
    d.sensitivity = std::move(sd);
  }
}

}  // namespace

void read_finger_files(const store::ResultsStore& db, std::int64_t run_id, ReportData& d) {
  // The printable fingers, when the run wrote them.
  d.finger_files.reset();
  if (const auto png = db.attachment(run_id, "fingers/preview.png")) {
    FingerFilesRecord f;
    f.preview_png = *png;
    if (const auto fj = db.attachment(run_id, "fingers/fingers.json")) {
      const json m = json::parse(*fj);
      const json& ds = m.at("design");
      f.d_f = ds.at("d_f_mm").get<double>();
      f.tip_depth = ds.at("tip_depth_mm").get<double>();
      f.mount = ds.value("mount", "");
      const json& fl = m.at("fingers");
      for (std::size_t i = 0; i < 2 && i < fl.size(); ++i) f.volume[i] = fl.at(i).at("volume_mm3").get<double>();
      if (fl.size() == 2) {
        const json& meas = fl.at(1).at("measured_on_mesh");
        f.measured_tip_distance = meas.at("tip_distance_mm").get<double>();
        f.measured_tip_depth = meas.at("tip_depth_mm").get<double>();
      }
    }
    d.finger_files = std::move(f);
  }
}

ReportData load_report_data(const store::ResultsStore& db, std::optional<std::int64_t> run_id) {
  const std::string where = db.path().string();
  if (!run_id) {
    run_id = db.latest_finished_run();
    if (!run_id) throw InputError(where + ": the results store has no finished run to report");
  }
  const auto run = db.run(*run_id);
  if (!run) throw InputError(where + ": run " + std::to_string(*run_id) + " does not exist in the results store");
  if (run->finished.empty() || run->result_json.empty()) {
    throw InputError(where + ": run " + std::to_string(*run_id) +
                     " did not finish (it was interrupted); rerun the job to complete it");
  }
  ReportData d;
  d.run = *run;
  d.db_path = where;
  json r;
  try {
    r = json::parse(run->result_json);
  } catch (const json::exception& e) {
    throw InputError(where + ": run " + std::to_string(*run_id) + ": its stored result is not valid JSON: " + e.what());
  }
  try {
    read_settings(r.at("settings"), d);
    if (const auto p = r.find("provenance"); p != r.end()) {
      d.computed_rows = p->value("computed_rows", std::uint64_t{0});
      d.reused_rows = p->value("reused_rows", std::uint64_t{0});
    }
    read_finger_files(db, *run_id, d);
    d.validation_json = db.attachment(*run_id, "validation.json");
    d.verify_json = db.attachment(*run_id, "verify.json");
    read_parts(db, *run_id, r, d);
    read_designs(r, d);
    read_comparison(r, d);
    read_sensitivity(r, d);
    read_optimiser(r, d);
  } catch (const json::exception& e) {
    throw InputError(where + ": run " + std::to_string(*run_id) + ": its stored result lacks what the report needs (" +
                     e.what() + "); was it written by another fingerforge version?");
  }
  return d;
}

}  // namespace fingerforge::report
