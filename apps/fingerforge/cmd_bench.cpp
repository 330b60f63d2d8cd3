// fingerforge bench [JOB]: the design run in-process, timed per stage (issue 4 item 9), with
// the chosen design's fingers and the report as `design` writes them (issue 16).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/design/search.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "fingerforge/store/store.hpp"
#include <tbb/task_arena.h>

#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/sim/executor.hpp"
#include "fingerforge/sim/validate.hpp"
#ifdef FINGERFORGE_HAVE_MPI
#include "fingerforge/cluster/trials.hpp"
#endif
#endif


namespace fingerforge::cli {

grasp::LpBackend lp_backend_arg(const std::string& name);

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BenchArgs {
  std::string job;
  bool json = false;
  bool scale = false;
  int threads = 0;
  std::string lp = "in-house";
  std::string work;
  bool no_report = false;
  bool no_fingers = false;
  bool optimiser = false;
  bool cluster = false;
  int physics = -1;  // with --cluster: the validation's perturbed trials per grasp (-1: no physics)
  std::uint64_t max_poses = kDefaultMaxEvaluations;
};

// The demo job exactly as `fingerforge demo` writes it (its gripper included: without it the
// physical method's 80 mm stroke rejects the housing and the cover, and no design is chosen).
Job demo_job(const fs::path& dir) { return read_job(write_demo_job(dir)); }

json stage_json(const DesignRun& r) {
  return {{"load_s", r.times.load_s},
          {"search_s", r.times.search_s},
          {"store_s", r.times.store_s},
          {"store_writer_s", r.times.store_writer_s},
          {"output_s", r.times.output_s},
          {"total_s", r.times.total_s},
          {"poses", r.result.stats.poses},
          {"lp_solves", r.result.stats.lp_solves},
          {"line_queries", r.result.stats.line_queries},
          {"theta_solve_tries", r.result.stats.theta_solve_tries},
          {"theta_solved", r.result.stats.theta_solved}};
}

DesignRunOptions fresh_run(const fs::path& dir, const std::string& tag, int threads, grasp::LpBackend lp) {
  DesignRunOptions opt;
  opt.out_dir = dir / tag;
  opt.db = dir / (tag + ".db");
  std::error_code ec;
  fs::remove(*opt.db, ec);  // a fresh store: everything is computed
  fs::remove(dir / (tag + ".db-wal"), ec);
  fs::remove(dir / (tag + ".db-shm"), ec);
  opt.threads = threads;
  opt.lp = lp;
  return opt;
}

DesignRun timed_run(const Job& job, const fs::path& dir, const std::string& tag, int threads, grasp::LpBackend lp,
                    std::uint64_t max_poses = kDefaultMaxEvaluations) {
  DesignRunOptions o = fresh_run(dir, tag, threads, lp);
  o.max_evaluations = max_poses;
  return run_design(job, o);
}

// --optimiser (issue 17 §4): the job's design space as the grid and by NLopt (the job's optimiser
// settings, or the defaults), each on a fresh store: both choices, the designs each evaluated and
// their wall times, and the ratios the goal is stated in.
json optimiser_bench(const Job& job, const fs::path& dir, const BenchArgs& a, grasp::LpBackend lp) {
  Job grid = job, nlopt = job;
  grid.optimiser.method = "grid";
  nlopt.optimiser.method = "nlopt";
  auto wall = [&](const Job& j, const char* tag, DesignRun& out) {
    const auto t0 = std::chrono::steady_clock::now();
    out = timed_run(j, dir, tag, a.threads, lp, a.max_poses);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  DesignRun g, n;
  const double g_s = wall(grid, "grid", g), n_s = wall(nlopt, "nlopt", n);
  auto fs_of = [](const DesignRun& r) {
    return r.result.chosen ? json(r.result.summaries[*r.result.chosen].score) : json(nullptr);
  };
  auto label = [&](const DesignRun& r) {
    return r.result.chosen ? json(design_label(r.result.designs[*r.result.chosen], job.finger)) : json(nullptr);
  };
  json o{{"algorithm", nlopt.optimiser.algorithm},
         {"polish", nlopt.optimiser.polish},
         {"max_evaluations", nlopt.optimiser.max_evaluations},
         {"grid_designs", g.result.designs.size()},
         {"grid_fs", fs_of(g)},
         {"grid_design", label(g)},
         {"grid_wall_s", g_s},
         {"nlopt_designs", n.optimiser->evaluations.size()},
         {"nlopt_fs", fs_of(n)},
         {"nlopt_design", label(n)},
         {"nlopt_wall_s", n_s},
         {"evaluation_ratio", static_cast<double>(n.optimiser->evaluations.size()) /
                                  static_cast<double>(std::max<std::size_t>(1, g.result.designs.size()))},
         {"time_ratio", n_s / g_s}};
  o["fs_ratio"] = g.result.chosen && n.result.chosen ? json(o["nlopt_fs"].get<double>() / o["grid_fs"].get<double>())
                                                      : json(nullptr);
  return o;
}

#ifdef FINGERFORGE_HAVE_SIM
// The physics' units (issue 19, docs/scaling.md "The physics"): the trials of a validation of
// the bench's run, each on one thread here, timed, with the bytes its messages would take on
// ranks and each model's build (make_sim_part and the MuJoCo model: what a worker does before
// its first trial on it).
class MeasuringExecutor final : public sim::TrialExecutor {
 public:
  std::vector<double> task_s, task_bytes, sent_bytes, model_bytes, build_s;
  std::vector<std::size_t> task_model;  // into build_s, over every run's models
  std::vector<sim::TrialOutcome> run(const std::vector<sim::TrialModel>& models, const std::vector<sim::TrialTask>& tasks,
                                     const sim::TrialExecutor::Finished& finished) override {
    std::vector<std::size_t> id(models.size(), SIZE_MAX);
    for (const sim::TrialTask& t : tasks) {
      if (id[t.model] != SIZE_MAX) continue;
      id[t.model] = build_s.size();
      const auto t0 = std::chrono::steady_clock::now();
      const sim::SimPart part = sim::make_sim_part(models[t.model].inputs);
      const sim::SimModel model(part, models[t.model].inputs.fingers, models[t.model].physics);
      build_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
#ifdef FINGERFORGE_HAVE_MPI
      model_bytes.push_back(static_cast<double>(cluster::model_message_bytes(models[t.model])));
#endif
    }
    std::vector<sim::TrialOutcome> out = sim::run_here(models, tasks, 1, finished);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      task_s.push_back(out[i].seconds);
      task_model.push_back(id[tasks[i].model]);
#ifdef FINGERFORGE_HAVE_MPI
      task_bytes.push_back(static_cast<double>(cluster::outcome_message_bytes(out[i], tasks[i].grip_search)));
      sent_bytes.push_back(static_cast<double>(cluster::task_message_bytes(tasks[i])));
#endif
    }
    return out;
  }
};

json stats_json(std::vector<double> v) {
  if (v.empty()) return nullptr;
  double sum = 0.0;
  for (double x : v) sum += x;
  std::sort(v.begin(), v.end());
  const auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<std::size_t>(f * v.size()))]; };
  return {{"mean", sum / static_cast<double>(v.size())}, {"median", q(0.5)}, {"p90", q(0.9)}, {"max", v.back()},
          {"min", v.front()}, {"count", v.size()}};
}

// The validation of the bench's run (its chosen, best-ε and worst grasps, `samples` perturbed
// trials each) through the measuring executor, and the predicted wall time of it and of a
// 10,000-trial verification (its units drawn in turn from the measured ones, 3 trials per
// model as --verify's default top 3 grasps) on N ranks of T threads.
json physics_bench(const fs::path& result_dir, const fs::path& db, int samples, int threads) {
  MeasuringExecutor m;
  sim::ValidationOptions o;
  o.db = db;
  o.settings.samples = samples;
  o.write_file = false;
  o.store = false;
  o.executor = &m;
  const auto t0 = std::chrono::steady_clock::now();
  (void)sim::validate_run(result_dir, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> big_s, big_build;
  std::vector<std::size_t> big_model;
  for (std::size_t i = 0; i < 10000; ++i) {
    big_s.push_back(m.task_s[i % m.task_s.size()]);
    big_model.push_back(i / 3);
    if (i % 3 == 0) big_build.push_back(m.build_s[big_build.size() % m.build_s.size()]);
  }
  double work = 0.0, big_work = 0.0, build = 0.0, big_build_s = 0.0;
  for (double x : m.task_s) work += x;
  for (double x : big_s) big_work += x;
  for (double x : m.build_s) build += x;
  for (double x : big_build) big_build_s += x;
  json predictions = json::array();
#ifdef FINGERFORGE_HAVE_MPI
  const int t = std::max(1, threads);
  for (int n : {2, 3, 16, 64, 256, 1024}) {
    const double v = cluster::predict_trials(m.task_s, m.task_model, m.build_s, n, t);
    const double b = cluster::predict_trials(big_s, big_model, big_build, n, t);
    predictions.push_back({{"ranks", n}, {"validation_s", v}, {"validation_speedup", (work + build) / t / v},
                           {"verify_10000_s", b}, {"verify_10000_speedup", (big_work + big_build_s) / t / b}});
  }
#else
  (void)threads;
#endif
  return {{"trials", m.task_s.size()},
          {"models", m.build_s.size()},
          {"trial_s", stats_json(m.task_s)},
          {"model_build_s", stats_json(m.build_s)},
          {"result_bytes", stats_json(m.task_bytes)},
          {"task_bytes", stats_json(m.sent_bytes)},
          {"model_bytes", stats_json(m.model_bytes)},
          {"work_s", work},
          {"validation_wall_s", wall},
          {"verify_10000_work_s", big_work},
          {"predictions", predictions}};
}
#endif

// docs/scaling.md's model of `mpirun -n N fingerforge design` (issue 19): its inputs measured on
// this machine — each work unit's (a (part, θ) task's) time on one thread and the bytes of its
// compact result, rank 0's store cost per row (its writer thread's), the parts' preparation
// (each rank's own) — and the search time it predicts for N ranks of T threads: the units in
// the run's chunks (the search stores a chunk before it reads the next, a barrier) scheduled
// in order on (N − 1)·T lanes, against rank 0's store writing the rows beside them, then rank
// 0's summaries.
json cluster_bench(const Job& job, const fs::path& dir, const BenchArgs& a, grasp::LpBackend lp) {
  const DesignRun base = timed_run(job, dir, "cluster", a.threads, lp, a.max_poses);
  SearchResult r;
  SearchLoop loop(base.parts, job, lp, r, nullptr, /*pose_checks=*/false);
  const std::size_t nt = r.grid.theta.size(), nd = r.designs.size(), ny = r.grid.y_o.size();
  std::vector<double> unit_s;
  std::vector<double> unit_bytes;
  tbb::task_arena one(1);
  for (std::size_t pi = 0; pi < base.parts.size(); ++pi) {
    for (std::size_t ti = 0; ti < nt; ++ti) {
      double bytes = 0.0;
      const auto t0 = std::chrono::steady_clock::now();
      one.execute([&] {
        loop.run({{pi, ti}}, [&](std::size_t, const std::vector<std::vector<PoseOutcome>>& slab) {
          for (const auto& row : slab) {
            bytes += static_cast<double>(row.size()) + 4.0;  // a check byte per pose, the kept count
            for (const PoseOutcome& o : row) {
              if (store::keeps_outcome(o.check)) bytes += 4.0 + static_cast<double>(sizeof(PoseOutcome));
            }
          }
        });
      });
      unit_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      unit_bytes.push_back(bytes);
    }
  }
  // The summaries (each design's FS, the best and worst grasps, their ε hulls): rank 0's own
  // work after the search, on its threads, whatever the number of ranks.
  const auto t_sum = std::chrono::steady_clock::now();
  tbb::task_arena rank0(a.threads > 0 ? a.threads : 1);
  rank0.execute([&] { summarize(base.parts, job, r, lp); });
  const double summaries_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sum).count();
  std::vector<double> sorted = unit_s;
  std::sort(sorted.begin(), sorted.end());
  const auto quantile = [&](double q) { return sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(q * sorted.size()))]; };
  double work = 0.0, bytes = 0.0;
  for (double s : unit_s) work += s;
  for (double b : unit_bytes) bytes += b;
  const double rows = static_cast<double>(base.computed_rows);
  const double row_s = rows > 0 ? base.times.store_writer_s / rows : 0.0;
  // The search's chunks, as StoredSearch cuts them for L lanes (run.cpp).
  const std::size_t chunk1 = std::clamp<std::size_t>((std::size_t{1} << 16) / std::max<std::size_t>(1, nd * ny), 1, 64);
  const std::size_t most = std::max<std::size_t>(1, 16 * (std::size_t{1} << 16) / std::max<std::size_t>(1, nd * ny));
  const auto search_time = [&](std::size_t lanes, bool cluster) {
    const std::size_t chunk = cluster ? std::max(chunk1, std::min(lanes, most)) : chunk1;
    double total = 0.0;
    for (std::size_t pi = 0; pi < base.parts.size(); ++pi) {
      for (std::size_t c0 = 0; c0 < nt; c0 += chunk) {
        std::vector<double> lane(lanes, 0.0);  // the units in order, each to the lane free first
        for (std::size_t ti = c0; ti < std::min(nt, c0 + chunk); ++ti) {
          *std::min_element(lane.begin(), lane.end()) += unit_s[pi * nt + ti];
        }
        total += *std::max_element(lane.begin(), lane.end());
      }
    }
    return std::max(total, cluster ? rows * row_s : 0.0) + summaries_s;
  };
  const int threads = a.threads > 0 ? a.threads : 1;
  json predictions = json::array();
  const double one_process = search_time(static_cast<std::size_t>(threads), false);
  for (int n : {2, 3, 16, 64, 256, 1024}) {
    const double t = search_time(static_cast<std::size_t>((n - 1) * threads), true);
    predictions.push_back({{"ranks", n}, {"search_s", t}, {"speedup", one_process / t}});
  }
  json physics = nullptr;
#ifdef FINGERFORGE_HAVE_SIM
  if (a.physics >= 0) physics = physics_bench(dir / "cluster", dir / "cluster.db", a.physics, threads);
#else
  if (a.physics >= 0) throw InputError("--physics: this fingerforge was built without MuJoCo and CGAL");
#endif
  return {{"units", unit_s.size()},
          {"physics", physics},
          {"poses_per_unit", nd * ny},
          {"unit_s", {{"mean", work / static_cast<double>(unit_s.size())}, {"median", quantile(0.5)},
                      {"p90", quantile(0.9)}, {"max", sorted.back()}, {"min", sorted.front()}}},
          {"work_s", work},
          {"bytes_per_unit", bytes / static_cast<double>(unit_s.size())},
          {"rows", rows},
          {"store_writer_s_per_row", row_s},
          {"parts_load_s", base.times.load_s},
          {"summaries_s", summaries_s},
          {"chunk_units", chunk1},
          {"threads_per_rank", threads},
          {"one_process_search_s", one_process},
          {"predictions", predictions}};
}

// The design run as `design` makes it: the run, then the fingers and the report when asked, each
// timed (PipelineResult); the wall time of all of it, as a user waits for it.
struct FullRun {
  PipelineResult result;
  double wall_s = 0.0;
};

FullRun timed_full_run(const Job& job, const fs::path& dir, const BenchArgs& a, grasp::LpBackend lp) {
  PipelineOptions po;
  po.design = fresh_run(dir, "base", a.threads, lp);
  po.design.max_evaluations = a.max_poses;
  po.fingers = !a.no_fingers;
  po.report = !a.no_report;
  const auto t0 = std::chrono::steady_clock::now();
  FullRun f{run_job(job, po), 0.0};
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

void print_run(const char* title, const DesignRun& r) {
  const auto& s = r.result.stats;
  std::printf("%s\n", title);
  std::printf("  load    %8.4f s  (%zu parts)\n", r.times.load_s, r.parts.size());
  std::printf("  search  %8.4f s  %10.0f poses/s  %10.0f LP solves/s  %10.0f line queries/s\n", r.times.search_s,
              static_cast<double>(s.poses) / r.times.search_s, static_cast<double>(s.lp_solves) / r.times.search_s,
              static_cast<double>(s.line_queries) / r.times.search_s);
  std::printf("  store   %8.4f s  (the writer thread's own %.4f s beside the search)\n  output  %8.4f s\n  total   %8.4f s  (%llu poses, %llu LP solves, %llu line queries)\n",
              r.times.store_s, r.times.store_writer_s, r.times.output_s, r.times.total_s, static_cast<unsigned long long>(s.poses),
              static_cast<unsigned long long>(s.lp_solves), static_cast<unsigned long long>(s.line_queries));
  if (s.theta_solve_tries > 0) {
    std::printf("  theta   %llu poses searched for a theta where finger 2's tips touch, %llu solved (grasp_space.theta_solve)\n",
                static_cast<unsigned long long>(s.theta_solve_tries), static_cast<unsigned long long>(s.theta_solved));
  }
}

void run_bench(const BenchArgs& a) {
  const fs::path dir = a.work.empty() ? fs::temp_directory_path() / ("fingerforge-bench-" + std::to_string(::getpid()))
                                      : fs::path(a.work);
  ensure_output_dir(dir);
  Job job = a.job.empty() ? demo_job(dir) : read_job(a.job);
  const grasp::LpBackend lp = lp_backend_arg(a.lp);
  if (a.cluster) {  // instead of the stage timings
    const json c = cluster_bench(job, dir, a, lp);
    if (a.json) {
      std::cout << json{{"cluster", c}}.dump(2) << "\n";
    } else {
      const json& u = c["unit_s"];
      std::printf("work units ((part, θ) tasks): %zu of %zu poses each; one thread: mean %.3f ms, median %.3f ms, "
                  "p90 %.3f ms, max %.3f ms; %.0f bytes of result each\n",
                  c["units"].get<std::size_t>(), c["poses_per_unit"].get<std::size_t>(), 1e3 * u["mean"].get<double>(),
                  1e3 * u["median"].get<double>(), 1e3 * u["p90"].get<double>(), 1e3 * u["max"].get<double>(),
                  c["bytes_per_unit"].get<double>());
      std::printf("rank 0's store: %.3f us per row (%.0f rows); its summaries %.3f s; parts prepared in %.3f s (by every "
                  "rank)\n",
                  1e6 * c["store_writer_s_per_row"].get<double>(), c["rows"].get<double>(), c["summaries_s"].get<double>(),
                  c["parts_load_s"].get<double>());
      std::printf("predicted search, %d thread(s) per rank (one process: %.3f s):\n", c["threads_per_rank"].get<int>(),
                  c["one_process_search_s"].get<double>());
      for (const json& p : c["predictions"]) {
        std::printf("  %5d ranks  %9.4f s  %6.2fx\n", p["ranks"].get<int>(), p["search_s"].get<double>(),
                    p["speedup"].get<double>());
      }
      if (const json& ph = c["physics"]; ph.is_object()) {
        const json& t = ph["trial_s"];
        const json& b = ph["model_build_s"];
        std::printf("physics units (trials and grip searches): %zu on %zu models; one thread: mean %.3f s, median "
                    "%.3f s, p90 %.3f s, max %.3f s; model build mean %.3f s, max %.3f s\n",
                    ph["trials"].get<std::size_t>(), ph["models"].get<std::size_t>(), t["mean"].get<double>(),
                    t["median"].get<double>(), t["p90"].get<double>(), t["max"].get<double>(), b["mean"].get<double>(),
                    b["max"].get<double>());
        if (ph["result_bytes"].is_object()) {
          std::printf("  bytes: a result %.0f mean (max %.0f), a model %.0f mean (max %.0f), a task %.0f mean\n",
                      ph["result_bytes"]["mean"].get<double>(), ph["result_bytes"]["max"].get<double>(),
                      ph["model_bytes"]["mean"].get<double>(), ph["model_bytes"]["max"].get<double>(),
                      ph["task_bytes"]["mean"].get<double>());
        }
        for (const json& p : ph["predictions"]) {
          std::printf("  %5d ranks  this validation %8.2f s (%6.2fx)   a 10,000-trial --verify %9.1f s (%7.2fx)\n",
                      p["ranks"].get<int>(), p["validation_s"].get<double>(), p["validation_speedup"].get<double>(),
                      p["verify_10000_s"].get<double>(), p["verify_10000_speedup"].get<double>());
        }
      }
    }
    if (a.work.empty()) {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
    return;
  }
  if (a.optimiser) {  // instead of the stage timings
    const json o = optimiser_bench(job, dir, a, lp);
    if (a.json) {
      std::cout << json{{"optimiser", o}}.dump(2) << "\n";
    } else {
      auto fs_text = [](const json& v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.4f", v.is_null() ? 0.0 : v.get<double>());
        return v.is_null() ? std::string("none") : std::string(b);
      };
      std::printf("optimiser against the grid (fresh stores, wall):\n");
      std::printf("  grid   %6zu designs  %9.2f s  FS %s  %s\n", o["grid_designs"].get<std::size_t>(),
                  o["grid_wall_s"].get<double>(), fs_text(o["grid_fs"]).c_str(),
                  o["grid_design"].is_null() ? "" : o["grid_design"].get<std::string>().c_str());
      std::printf("  nlopt  %6zu designs  %9.2f s  FS %s  %s (%s + %s, at most %d)\n",
                  o["nlopt_designs"].get<std::size_t>(), o["nlopt_wall_s"].get<double>(), fs_text(o["nlopt_fs"]).c_str(),
                  o["nlopt_design"].is_null() ? "" : o["nlopt_design"].get<std::string>().c_str(),
                  o["algorithm"].get<std::string>().c_str(), o["polish"].get<std::string>().c_str(),
                  o["max_evaluations"].get<int>());
      std::printf("  ratios: %.1f %% of the designs, %.1f %% of the time, FS %s of the grid's\n",
                  100 * o["evaluation_ratio"].get<double>(), 100 * o["time_ratio"].get<double>(),
                  o["fs_ratio"].is_null() ? "—" : (fs_text(100 * o["fs_ratio"].get<double>()) + " %").c_str());
    }
    if (a.work.empty()) {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
    return;
  }
  const FullRun full = timed_full_run(job, dir, a, lp);
  const DesignRun& base = full.result.run;
  const DesignRun one = timed_run(job, dir, "one", 1, lp);
  json out = stage_json(base);
  auto seconds = [](const std::optional<double>& s) { return s ? json(*s) : json(nullptr); };
  out["fingers_s"] = seconds(full.result.fingers_s);  // null: not written (--no-fingers)
  out["report_s"] = seconds(full.result.report_s);    // null: not written (--no-report)
  out["wall_s"] = full.wall_s;                        // the design run with its fingers and report
  out["threads_1_search_s"] = one.times.search_s;
  out["thread_speedup"] = one.times.search_s / base.times.search_s;
  // The search alone (run_search: no store, so no writer thread beside it on the other core),
  // on one thread and on all, best of three each: the parallel loop's own speed-up.
  const auto search_alone = [&](int threads) {
    double best = 0.0;
    for (int k = 0; k < 3; ++k) {
      SearchOptions so;
      so.lp = lp;
      so.threads = threads;
      const auto t0 = std::chrono::steady_clock::now();
      const SearchResult r = run_search(base.parts, job, so);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = k == 0 ? s : std::min(best, s);
    }
    return best;
  };
  const double alone_1 = search_alone(1), alone_n = search_alone(a.threads);
  out["search_alone_1_s"] = alone_1;
  out["search_alone_s"] = alone_n;
  out["search_alone_speedup"] = alone_1 / alone_n;
  std::optional<DesignRun> fine;
  if (a.scale) {
    Job f = job;
    f.grasp_space.theta.step /= 10;
    f.grasp_space.y_o.step /= 10;
    fine = timed_run(f, dir, "scale", a.threads, lp);
    out["scale"] = stage_json(*fine);
    out["scale"]["pose_ratio"] = static_cast<double>(fine->result.stats.poses) / static_cast<double>(base.result.stats.poses);
    out["scale"]["time_ratio"] = fine->times.search_s / base.times.search_s;
  }
  if (a.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    print_run("design run, all threads:", base);
    auto later = [](const char* name, const std::optional<double>& s) {
      if (s) {
        std::printf("  %-7s %8.4f s\n", name, *s);
      } else {
        std::printf("  %-7s        — (not asked)\n", name);
      }
    };
    later("fingers", full.result.fingers_s);
    later("report", full.result.report_s);
    std::printf("  wall    %8.4f s  (the run with its fingers and report, as design writes them)\n", full.wall_s);
    std::printf("search on 1 thread: %.4f s; speed-up with all threads: %.2fx\n", one.times.search_s,
                one.times.search_s / base.times.search_s);
    std::printf("search alone (no store), best of 3: %.4f s on 1 thread, %.4f s on all: %.2fx\n", alone_1, alone_n,
                alone_1 / alone_n);
    if (fine) {
      print_run("10x finer theta and y_o steps:", *fine);
      std::printf("finer grid: %.1fx the poses, %.1fx the search time\n", out["scale"]["pose_ratio"].get<double>(),
                  out["scale"]["time_ratio"].get<double>());
    }
  }
  if (a.work.empty()) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Time a design run per stage (default: the demo parts, SPEC's default "
                                              "spaces), on all threads and on one; --scale adds a 10x finer grid");
  cmd->add_option("job", a->job, "job file (default: the demo job)");
  cmd->add_flag("--json", a->json,
                "print JSON: load_s, search_s, store_s, output_s, total_s, fingers_s, report_s, wall_s, poses, lp_solves, …");
  cmd->add_flag("--scale", a->scale, "also run with theta and y_o steps ten times finer");
  add_threads_option(cmd, a->threads);
  add_lp_option(cmd, a->lp);
  cmd->add_option("--work", a->work, "keep the bench's parts, stores and outputs in this folder");
  cmd->add_flag("--no-report", a->no_report, "do not write (and time) the report");
  cmd->add_flag("--no-fingers", a->no_fingers, "do not write (and time) the chosen design's finger files");
  cmd->add_flag("--optimiser", a->optimiser,
                "instead of the stage timings: the job's design space as the grid and by NLopt (optimiser.method "
                "nlopt with the job's settings), each on a fresh store: both choices, the designs evaluated, the "
                "times and their ratios (issue 17 §4)");
  cmd->add_flag("--cluster", a->cluster,
                "instead of the stage timings: the inputs of docs/scaling.md's model of an MPI run (each work unit's "
                "time and result size, rank 0's store cost per row, the parts' preparation) and the search time it "
                "predicts on 2 … 1024 ranks of --threads threads (issue 19)");
  cmd->add_option("--physics", a->physics,
                  "with --cluster: also the physics' units, the trials of a validation of the run with this many "
                  "perturbed trials per grasp, and the wall time predicted for it and a 10,000-trial --verify")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-poses", a->max_poses,
                  "as design's: refuse a run of more pose evaluations than this (default 20000000)");
  cmd->callback([a] { run_bench(*a); });
}

}  // namespace fingerforge::cli
