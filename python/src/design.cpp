// fingerforge.Job, fingerforge.design and what follows a run (docs/python.md "Design runs"): the
// library's job reader (design/job.hpp) and pipeline (pipeline/pipeline.hpp), the call the CLI's
// `design` makes. A run releases the GIL; Ctrl-C stops it through DesignRunOptions::should_stop
// with the finished chunks stored, and is raised as KeyboardInterrupt once the call returns.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/core/outcome.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "fingerforge/report/report.hpp"
#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/sim/validate.hpp"
#endif

namespace fingerforge::py_bindings {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

grasp::LpBackend lp_arg(const std::string& name) {
  const auto b = grasp::parse_lp_backend(name);
  if (!b) throw InputError("lp: expected 'in-house' or 'clp', found '" + name + "'");
  return *b;
}

void threads_arg(int threads) {
  if (threads < 0) throw InputError("threads: expected a number of threads ≥ 1 (0: all cores), found " + std::to_string(threads));
}

py::dict design_dict(const Design& d) {
  py::dict out;
  out["d_f"] = d.d_f;
  out["offset"] = d.offset;
  out["tips_1"] = d.tips_1;
  out["d_1"] = d.tips_1 == 2 ? py::object(py::float_(d.d_1)) : py::object(py::none());
  out["tip_depth"] = d.tip_depth;
  return out;
}

// A table handed to Python as a dict of NumPy arrays, its keys in the order the columns are
// added (Result.poses' and Result.designs' order, and so a DataFrame's). add() makes a column of
// `rows` (or rows × cols, C order) values for the caller to fill through the pointer it returns.
class Columns {
 public:
  template <class T>
  T* add(const char* name, std::size_t rows) {
    return put(name, py::array_t<T>(static_cast<py::ssize_t>(rows)));
  }
  template <class T>
  T* add(const char* name, std::size_t rows, std::size_t cols) {
    return put(name, py::array_t<T>({rows, cols}));
  }
  py::dict& dict() { return dict_; }

 private:
  template <class T>
  T* put(const char* name, py::array_t<T> a) {
    dict_[name] = a;
    return a.mutable_data();
  }
  py::dict dict_;
};

// One design run's outcome, shared by the Python Result and the arrays it hands out.
struct PyRun {
  PipelineResult result;
  const DesignRun& run() const { return result.run; }
};

// Every (part, design, pose) of the run, or its feasible poses only, as columns. The measures
// of a rejected pose are NaN, its check read from the store (the outcome table keeps only the
// feasible outcomes and counts; the row is in the store).
py::dict pose_table(const PyRun& self, bool feasible_only) {
  const SearchResult& r = self.run().result;
  const OutcomeTable& t = r.outcomes;
  const PoseGrid& g = r.grid;
  std::size_t n = 0;
  for (std::size_t pi = 0; pi < t.parts(); ++pi) {
    for (std::size_t di = 0; di < t.designs(); ++di) {
      if (!feasible_only) {
        n += t.poses();
      } else {
        t.for_each_feasible(pi, di, [&](std::size_t, const PoseOutcome&) { ++n; });
      }
    }
  }
  Columns out;
  auto* pp = out.add<std::int32_t>("part", n);
  auto* pd = out.add<std::int32_t>("design", n);
  auto* pk = out.add<std::int64_t>("pose", n);
  // θ (solved), the grid's θ, y_o, then (after the check) the measures.
  double* col[11] = {out.add<double>("theta", n), out.add<double>("theta_grid", n), out.add<double>("y_o", n)};
  auto* pc = out.add<std::uint8_t>("check", n);
  double** measure = col + 3;
  for (const char* m : {"q_fc", "q_com", "q_r", "q_v", "q_net", "v", "f_req", "q_hold"}) *measure++ = out.add<double>(m, n);
  std::size_t i = 0;
  auto put = [&](std::size_t pi, std::size_t di, std::size_t k, Check c, const PoseOutcome* o) {
    pp[i] = static_cast<std::int32_t>(pi);
    pd[i] = static_cast<std::int32_t>(di);
    pk[i] = static_cast<std::int64_t>(k);
    pc[i] = static_cast<std::uint8_t>(c);
    col[1][i] = g.theta_of(k);
    col[2][i] = g.y_o_of(k);
    if (o) {
      const Measures& m = o->m;
      col[0][i] = pose_of(g, k, *o).theta;
      const double vals[] = {m.q_fc, m.q_com, m.q_r, m.q_v, m.q_net, m.v, m.f_req, m.q_hold};
      for (int j = 0; j < 8; ++j) col[3 + j][i] = vals[j];
    } else {
      col[0][i] = g.theta_of(k);
      for (int j = 3; j < 11; ++j) col[j][i] = kNaN;
    }
    ++i;
  };
  for (std::size_t pi = 0; pi < t.parts(); ++pi) {
    for (std::size_t di = 0; di < t.designs(); ++di) {
      if (feasible_only) {
        t.for_each_feasible(pi, di, [&](std::size_t k, const PoseOutcome& o) { put(pi, di, k, Check::feasible, &o); });
        continue;
      }
      // Feasible poses come in pose order from for_each_feasible; the rest only by their check,
      // which the run's store holds (the outcome table keeps no byte per pose).
      std::vector<std::pair<std::size_t, PoseOutcome>> feasible;
      t.for_each_feasible(pi, di, [&](std::size_t k, const PoseOutcome& o) { feasible.emplace_back(k, o); });
      const std::vector<Check> checks = pose_checks(self.run(), pi, di);
      std::size_t f = 0;
      for (std::size_t k = 0; k < t.poses(); ++k) {
        if (f < feasible.size() && feasible[f].first == k) {
          put(pi, di, k, Check::feasible, &feasible[f].second);
          ++f;
        } else {
          put(pi, di, k, checks[k], nullptr);
        }
      }
    }
  }
  return out.dict();
}

// Per design: its parameters, feasible for the set, FS (NaN when not), and per part the best
// and worst pose (-1: none) and the feasible count.
py::dict design_table(const PyRun& self) {
  const SearchResult& r = self.run().result;
  const std::size_t nd = r.summaries.size(), np = self.run().parts.size();
  Columns out;
  double* d_f = out.add<double>("d_f", nd);
  double* offset = out.add<double>("offset", nd);
  auto* tips_1 = out.add<std::int32_t>("tips_1", nd);
  double* d_1 = out.add<double>("d_1", nd);
  double* tip_depth = out.add<double>("tip_depth", nd);
  bool* feasible = out.add<bool>("feasible_for_set", nd);
  double* fs = out.add<double>("fs", nd);
  auto* best = out.add<std::int64_t>("best_pose", nd, np);
  auto* worst = out.add<std::int64_t>("worst_pose", nd, np);
  auto* count = out.add<std::int64_t>("feasible_count", nd, np);
  py::list why;
  for (std::size_t di = 0; di < nd; ++di) {
    const DesignSummary& s = r.summaries[di];
    d_f[di] = s.design.d_f;
    offset[di] = s.design.offset;
    d_1[di] = s.design.tips_1 == 2 ? s.design.d_1 : kNaN;
    tip_depth[di] = s.design.tip_depth;
    tips_1[di] = s.design.tips_1;
    feasible[di] = s.feasible_for_set;
    fs[di] = s.feasible_for_set ? s.score : kNaN;
    why.append(s.why_infeasible);
    for (std::size_t pi = 0; pi < np; ++pi) {
      const PartDesignSummary& p = s.parts[pi];
      const std::size_t at = di * np + pi;
      best[at] = p.best ? static_cast<std::int64_t>(*p.best) : -1;
      worst[at] = p.worst ? static_cast<std::int64_t>(*p.worst) : -1;
      count[at] = static_cast<std::int64_t>(p.feasible);
    }
  }
  out.dict()["why_infeasible"] = why;
  return out.dict();
}

// design --verify's settings (pipeline/verify.hpp): K, the share of the best FS, the designs, the
// cycles; keys as result.json's "verify.settings" names them.
std::optional<VerifyOptions> verify_arg(const std::optional<py::dict>& verify) {
  if (!verify) return std::nullopt;
  VerifyOptions v;
  for (auto [key, value] : *verify) {
    const std::string k = py::str(key);
    if (k == "grasps") {
      v.settings.grasps = value.cast<int>();
    } else if (k == "within") {
      v.settings.within = value.cast<double>();
    } else if (k == "max_designs") {
      v.settings.max_designs = value.cast<int>();
    } else if (k == "cycles") {
      if (!value.is_none()) v.cycles = value.cast<int>();
    } else {
      throw InputError("verify: unknown key '" + k + "'; valid keys: grasps, within, max_designs, cycles");
    }
  }
  v.settings.validate("verify");
  if (v.cycles && *v.cycles < 0) throw InputError("verify.cycles: expected a whole number ≥ 0, found " + std::to_string(*v.cycles));
  return v;
}

std::shared_ptr<PyRun> design(const Job& job, const std::filesystem::path& out, std::optional<std::filesystem::path> db,
                              bool write_outputs, bool keep_pose_checks, int threads, const std::string& lp,
                              std::optional<std::uint64_t> max_poses, bool fingers, bool report, bool pdf,
                              std::optional<py::dict> verify, std::optional<py::function> progress) {
  threads_arg(threads);
  PipelineOptions po;
  DesignRunOptions& o = po.design;
  o.out_dir = out;
  o.db = std::move(db);
  o.lp = lp_arg(lp);
  o.threads = threads;
  o.write_outputs = write_outputs;
  o.keep_pose_checks = keep_pose_checks;  // a temporary store: the per-pose table cannot read it later
  if (max_poses) o.max_evaluations = *max_poses;
  po.fingers = fingers;
  po.report = report;
  po.report_pdf = pdf;
  po.verify = verify_arg(verify);  // its threads and LP are the design's (run_job)
  SignalPoll poll;
  std::atomic<bool> failed{false};  // a progress callback raised: stop at the next poll
  std::mutex callback;              // one callback at a time, in the order of their calls' GIL
  if (progress) {
    // Held through a shared_ptr: the library copies its options (the optimiser's inner runs)
    // without the GIL, which may copy a shared_ptr but not a Python reference.
    auto cb = std::make_shared<py::function>(*progress);
    o.progress = [&, cb](const char* stage, std::size_t done, std::size_t total) {
      if (failed) return;
      std::lock_guard lk(callback);
      py::gil_scoped_acquire gil;
      try {
        (*cb)(stage, done, total);
      } catch (py::error_already_set&) {
        poll.keep_current_error();
        failed = true;
      }
    };
  }
  // Polled on this (the calling) thread: Ctrl-C is seen here, a callback's error from a worker.
  o.should_stop = [&] { return poll() || failed; };
  auto res = std::make_shared<PyRun>();
  try {
    py::gil_scoped_release release;
    res->result = run_job(job, po);
  } catch (const Interrupted&) {
    if (poll.has_error()) poll.rethrow();  // KeyboardInterrupt, or the callback's exception
    throw;
  }
  if (poll.has_error()) poll.rethrow();  // a callback's error after the last poll
  return res;
}

}  // namespace

void init_design(py::module_& m) {
  py::class_<Job>(m, "_Job")
      .def_static(
          "read",
          [](const std::filesystem::path& path) {
            py::gil_scoped_release release;
            return read_job(path);
          },
          py::arg("path"))
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source, const std::filesystem::path& base_dir) {
            return parse_job(text, source, base_dir);
          },
          py::arg("text"), py::arg("source"), py::arg("base_dir"))
      .def_property_readonly("path", [](const Job& j) { return j.path; })
      .def_property_readonly("method", [](const Job& j) { return std::string(method_name(j.method)); })
      .def("settings_json", [](const Job& j) { return job_settings_json(j).dump(); })
      .def("parts",
           [](const Job& j) {
             py::list out;
             for (const PartSpec& p : j.parts) {
               py::dict d;
               d["name"] = p.name;
               d["file"] = p.file;
               d["mass"] = p.mass_g;
               d["friction"] = p.friction;
               d["units"] = std::string(unit_name(p.load.units));
               d["up"] = std::string(up_axis_name(p.load.up));
               out.append(d);
             }
             return out;
           })
      .def("designs",
           [](const Job& j) {
             py::list out;
             for (const Design& d : design_space(j.finger)) out.append(design_dict(d));
             return out;
           })
      .def("estimate", [](const Job& j) {
        const RunEstimate e = estimate_run(j);
        py::dict d;
        d["parts"] = e.parts;
        d["designs"] = e.designs;
        d["poses"] = e.poses;
        d["evaluations"] = e.evaluations;
        d["memory_bytes"] = e.memory_bytes;
        d["store_bytes"] = e.store_bytes;
        d["text"] = estimate_text(e);
        return d;
      });
  m.def("default_job_yaml", &default_job_yaml);
  m.attr("default_max_poses") = kDefaultMaxEvaluations;

  py::list checks;
  for (int c = 0; c < kNumChecks; ++c) checks.append(std::string(check_name(static_cast<Check>(c))));
  m.attr("check_names") = py::tuple(checks);

  py::class_<PyRun, std::shared_ptr<PyRun>>(m, "_Run")
      .def("result_json", [](const PyRun& r) { return result_json(r.run()).dump(); })
      .def("summary", [](const PyRun& r) { return summary_text(r.run()); })
      .def("pose_table", &pose_table, py::arg("feasible_only") = false)
      .def("design_table", &design_table)
      .def_property_readonly("chosen",
                             [](const PyRun& r) -> std::optional<std::size_t> { return r.run().result.chosen; })
      .def_property_readonly("run_id", [](const PyRun& r) { return r.run().run_id; })
      .def_property_readonly("db_path", [](const PyRun& r) { return r.run().db_path; })
      .def_property_readonly("out_dir", [](const PyRun& r) { return r.run().out_dir; })
      .def_property_readonly("computed_rows", [](const PyRun& r) { return r.run().computed_rows; })
      .def_property_readonly("reused_rows", [](const PyRun& r) { return r.run().reused_rows; })
      .def_property_readonly("parts", [](const PyRun& r) {
        py::list out;
        for (const PreparedPart& p : r.run().parts) out.append(p.spec.name);
        return out;
      })
      .def_property_readonly("theta", [](const PyRun& r) { return r.run().result.grid.theta; })
      .def_property_readonly("y_o", [](const PyRun& r) { return r.run().result.grid.y_o; })
      .def_property_readonly("warnings", [](const PyRun& r) {
        py::list out;
        for (const Warning& w : r.run().warnings) out.append(py::make_tuple(w.code, w.message));
        return out;
      })
      .def_property_readonly("times", [](const PyRun& r) {
        const StageTimes& t = r.run().times;
        py::dict d;
        d["load_s"] = t.load_s;
        d["search_s"] = t.search_s;
        d["store_s"] = t.store_s;
        d["output_s"] = t.output_s;
        d["total_s"] = t.total_s;
        if (r.result.fingers_s) d["fingers_s"] = *r.result.fingers_s;
        if (r.result.report_s) d["report_s"] = *r.result.report_s;
        return d;
      })
      .def(
          "write_fingers",
          [](const PyRun& r, const std::filesystem::path& out) {
            std::string line;
            bool ok = false;
            {
              py::gil_scoped_release release;
              ok = write_chosen_fingers(r.run(), out, line);
            }
            return py::make_tuple(ok, line);
          },
          py::arg("out"));

  m.def("design", &design, py::arg("job"), py::arg("out"), py::arg("db"), py::arg("write_outputs"),
        py::arg("keep_pose_checks"), py::arg("threads"), py::arg("lp"), py::arg("max_poses"), py::arg("fingers"), py::arg("report"),
        py::arg("pdf"), py::arg("verify"), py::arg("progress"));

  m.def(
      "report",
      [](const std::filesystem::path& db, const std::filesystem::path& out, std::optional<std::int64_t> run,
         bool pdf) {
        report::ReportOptions o;
        o.out_dir = out;
        o.run_id = run;
        o.pdf = pdf;
        report::ReportFiles f;
        {
          py::gil_scoped_release release;
          f = report::write_report(db, o);
        }
        py::dict d;
        d["run_id"] = f.run_id;
        d["html"] = f.html;
        d["files"] = f.files;
        d["figures"] = f.figures;
        return d;
      },
      py::arg("db"), py::arg("out"), py::arg("run") = py::none(), py::arg("pdf") = false);

#ifdef FINGERFORGE_HAVE_SIM
  m.def(
      "validate",
      [](const std::filesystem::path& result_dir, std::optional<std::filesystem::path> db, int threads,
         std::optional<int> samples, std::optional<int> cycles, std::optional<double> grip_force,
         std::optional<double> load, bool chosen_only, bool write_file) {
        threads_arg(threads);
        sim::ValidationOptions o;
        o.db = std::move(db);
        o.threads = threads;
        o.settings.samples = samples;
        if (cycles) o.settings.trial.cycles = *cycles;
        o.settings.grip_force = grip_force;
        o.settings.load = load;
        o.settings.chosen_only = chosen_only;
        o.write_file = write_file;
        sim::ValidationResult v;
        {
          py::gil_scoped_release release;
          v = sim::validate_run(result_dir, o);
        }
        return py::make_tuple(v.json.dump(), sim::validation_summary_text(v));
      },
      py::arg("result_dir"), py::arg("db"), py::arg("threads"), py::arg("samples"), py::arg("cycles"),
      py::arg("grip_force"), py::arg("load"), py::arg("chosen_only"), py::arg("write_file"));
#endif
}

}  // namespace fingerforge::py_bindings
