// fingerforge design JOB.yaml: the design search end to end (issue 4).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "commands.hpp"
#include "options.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "progress.hpp"
#include "run_text.hpp"
#ifdef FINGERFORGE_HAVE_MPI
#include "fingerforge/cluster/cluster.hpp"
#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/cluster/trials.hpp"
#endif
#endif

namespace fingerforge::cli {

namespace {

struct DesignArgs {
  std::string job;
  std::string out = "out";
  std::string db;
  std::string lp = "in-house";
  int threads = 0;
  bool print_defaults = false;
  bool no_report = false;
  bool pdf = false;
  bool no_fingers = false;
  bool no_robot = false;
  bool quiet = false;
  bool validate = false;
  std::string verify;                  // --verify [K]: "" when not given
  double verify_within = 5.0;          // %
  int verify_designs = 5;
  std::optional<int> verify_cycles;
  std::uint64_t max_poses = kDefaultMaxEvaluations;
};

}  // namespace

// --verify's K: a whole number ≥ 1. The value is read as text so that `design --verify JOB`
// (the job taken for K) says what happened.
static int verify_grasps_arg(const std::string& text) {
  int k = 0;
  std::size_t used = 0;
  try {
    k = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || used == 0 || k < 1) {
    throw InputError("--verify: expected a number of grasps per part ≥ 1, found '" + text +
                     "' (give the job file before --verify, or write --verify=K)");
  }
  return k;
}

grasp::LpBackend lp_backend_arg(const std::string& name) {
  const auto b = grasp::parse_lp_backend(name);
  if (!b) throw InputError("--lp: expected 'in-house' or 'clp', found '" + name + "'");
  return *b;
}

void add_design_command(CLI::App& app) {
  auto a = std::make_shared<DesignArgs>();
  CLI::App* cmd = app.add_subcommand("design", "Run a design job: search grasps and fingertip designs together and "
                                               "choose the fingertip that grasps every part best");
  cmd->add_option("job", a->job, "the job file (YAML); see --print-defaults");
  cmd->add_option("--out", a->out, "output folder (default: out)");
  cmd->add_option("--db", a->db, "results store (default: OUT/fingerforge.db)");
  add_threads_option(cmd, a->threads);
  add_lp_option(cmd, a->lp);
  cmd->add_flag("--print-defaults", a->print_defaults, "print a complete job with every default and exit");
  cmd->add_flag("--no-report", a->no_report, "do not write the report");
  cmd->add_flag("--pdf", a->pdf, "also write figures/figures.pdf, every figure of the report a page");
  cmd->add_flag("--no-fingers", a->no_fingers, "do not write the finger CAD files (nor the robot model)");
  cmd->add_flag("--no-robot", a->no_robot,
                "do not write the hand with the fingers as URDF/MJCF and grasps.json (fingers/robot/)");
  cmd->add_flag("--quiet", a->quiet, "no progress bar, load warnings or notes: the summary and what failed");
  cmd->add_option("--max-poses", a->max_poses,
                  "refuse a job of more pose evaluations (parts × designs × poses) than this (default 20000000)");
  cmd->add_flag("--validate", a->validate,
                "then try the chosen, best-ε and worst grasps in MuJoCo, as `fingerforge validate OUT` does "
                "(docs/validation.md)");
  CLI::Option* verify =
      cmd->add_option("--verify", a->verify,
                      "then simulate the top K grasps (default 3) of every part on the best designs once each and "
                      "choose the design by what held (docs/validation.md \"design --verify\")")
          ->expected(0, 1)
          ->default_str("3")
          ->type_name("[K]");
  cmd->add_option("--verify-within", a->verify_within,
                  "--verify tries the designs whose FS is within this many percent of the best (default 5)")
      ->needs(verify);
  cmd->add_option("--verify-designs", a->verify_designs, "--verify tries at most this many designs (default 5)")
      ->needs(verify);
  cmd->add_option("--verify-cycles", a->verify_cycles,
                  "pick-and-place cycles of each --verify trial before the load (default 5, as validate)")
      ->needs(verify);
  cmd->callback([a, verify] {
    if (a->print_defaults) {
      std::cout << default_job_yaml();
      return;
    }
    const auto t_start = std::chrono::steady_clock::now();
    if (verify->count() > 0) (void)verify_grasps_arg(a->verify);  // before the job: `--verify JOB` took the job
    if (a->job.empty()) throw InputError("design: give a job file (or --print-defaults for a template)");
    if (a->threads < 0) throw InputError("--threads: expected a number of threads ≥ 1 (0: all cores)");
#ifdef FINGERFORGE_HAVE_MPI
    // mpirun -n N (docs/scaling.md): ranks 1 … N−1 evaluate rank 0's search tasks and print nothing.
    cluster::Session* session = cluster::current_session();
    if (session != nullptr && session->active() && session->rank() > 0) {
      cluster::serve(*session, a->job, lp_backend_arg(a->lp), a->threads);
      return;
    }
    std::unique_ptr<cluster::ClusterExecutor> executor;
    if (session != nullptr && session->active()) executor = std::make_unique<cluster::ClusterExecutor>(*session);
#ifdef FINGERFORGE_HAVE_SIM
    // --verify's and --validate's trials to the same workers, one trial per free thread.
    std::unique_ptr<cluster::ClusterTrialExecutor> trial_executor;
    if (executor) trial_executor = std::make_unique<cluster::ClusterTrialExecutor>(*session, executor.get());
#endif
#endif
    const Job job = read_job(a->job);
    PipelineOptions po;
    DesignRunOptions& opt = po.design;
#ifdef FINGERFORGE_HAVE_MPI
    opt.executor = executor.get();
#ifdef FINGERFORGE_HAVE_SIM
    po.validation_executor = trial_executor.get();
#endif
#endif
    opt.out_dir = a->out;
    if (!a->db.empty()) opt.db = a->db;
    opt.lp = lp_backend_arg(a->lp);
    opt.threads = a->threads;
    opt.max_evaluations = a->max_poses;
    po.fingers = !a->no_fingers;
    po.robot = !a->no_robot;
    po.report = !a->no_report;
    po.report_pdf = a->pdf;
    po.validate = a->validate;
    if (verify->count() > 0) {
      VerifyOptions vo;
      vo.settings.grasps = verify_grasps_arg(a->verify);
      if (!(a->verify_within >= 0 && a->verify_within < 100)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%g", a->verify_within);
        throw InputError(std::string("--verify-within: expected a percentage in [0, 100), found ") + buf);
      }
      vo.settings.within = a->verify_within / 100.0;
      if (a->verify_designs < 1) {
        throw InputError("--verify-designs: expected a whole number ≥ 1, found " + std::to_string(a->verify_designs));
      }
      vo.settings.max_designs = a->verify_designs;
      if (a->verify_cycles && *a->verify_cycles < 0) {
        throw InputError("--verify-cycles: expected a whole number ≥ 0, found " + std::to_string(*a->verify_cycles));
      }
      vo.cycles = a->verify_cycles;
#if defined(FINGERFORGE_HAVE_MPI) && defined(FINGERFORGE_HAVE_SIM)
      vo.executor = trial_executor.get();
#endif
      po.verify = vo;
    }
    // The run's size before any work (issue 13); run_design refuses it above the limit.
    if (!a->quiet) std::fprintf(stderr, "design: %s\n", estimate_text(estimate_run(job)).c_str());
    ProgressBar bar(a->quiet), vbar(a->quiet), verify_bar(a->quiet);
    if (po.verify) {
      po.verify->progress = [&verify_bar](std::size_t done, std::size_t total) {
        verify_bar.update("verify trials", done, total);
      };
    }
    opt.progress = [&bar](const char* stage, std::size_t done, std::size_t total) { bar.update(stage, done, total); };
    po.validation_progress = [&vbar](std::size_t done, std::size_t total) { vbar.update("trials", done, total); };
    const PipelineResult res = run_job(job, po, [&](const PipelineEvent& e) {
      using K = PipelineEvent::Kind;
      switch (e.kind) {
        case K::designed:
          bar.finish();
          for (const Warning& w : e.run->warnings) std::fprintf(stderr, "warning: %s\n", w.message.c_str());
          if (!a->quiet) print_part_warnings(*e.run);
          std::printf("%s", summary_text(*e.run).c_str());
          break;
        case K::removed: note_removed(e.removed, a->quiet); break;
        case K::verified:
          if (!e.ok) {
            std::fprintf(stderr, "warning: --verify: no design was chosen, so there is nothing to verify\n");
            break;
          }
          verify_bar.finish();
          std::printf("%s", e.line.c_str());
          break;
        case K::validated:
          if (!e.ok) {
            std::fprintf(stderr, "warning: --validate: no design was chosen, so there is nothing to validate\n");
            break;
          }
          vbar.finish();
          if (!a->quiet) std::printf("%s", e.line.c_str());
          break;
        case K::fingers:
        case K::report: print_stage_line(e, a->quiet); break;
      }
    });
    const DesignRun& run = res.run;
    const bool chosen = run.result.chosen.has_value();
    const StageSeconds extra{res.fingers_s, res.validation_s, res.report_s, res.verify_s};
    if (!a->quiet) {
      std::printf("results in %s (run %lld in %s; %s computed, %llu reused) in %s\n", a->out.c_str(),
                  static_cast<long long>(run.run_id), run.db_path.string().c_str(),
                  plural(run.computed_rows, "row", "rows").c_str(), static_cast<unsigned long long>(run.reused_rows),
                  stage_times_text(seconds_since(t_start), run.times, extra).c_str());
    }
    if (!chosen) throw ExitStatus{kExitNoFeasibleDesign};
  });
}

}  // namespace fingerforge::cli
