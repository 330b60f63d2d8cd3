// fingerforge validate RESULT_DIR: the chosen fingers and grasps of a design run tried in
// MuJoCo after the paper's robot validation (issue 8, docs/validation.md).
#include <algorithm>
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>

#include "commands.hpp"
#include "options.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "progress.hpp"

#ifdef FINGERFORGE_HAVE_SIM
#include <nlohmann/json.hpp>

#include "fingerforge/sim/validate.hpp"
#ifdef FINGERFORGE_HAVE_MPI
#include "fingerforge/cluster/trials.hpp"
#endif
#endif

namespace fingerforge::cli {

bool write_run_report(const std::filesystem::path& db, std::int64_t run_id, const std::filesystem::path& out_dir,
                      std::string& line, bool pdf);

namespace {

struct ValidateArgs {
  std::string dir;
  std::string db;
  std::int64_t run = 0;
  int threads = 0;
  int samples = -1;
  int cycles = 5;
  double grip_force = 0.0;  // used only when --grip-force is given
  double tip_torsion = -1.0;  // used only when --tip-torsion is given
  double closing_speed = 50.0;
  double load = 5.0;
  double timestep = 0.0;  // used only when --timestep is given
  int held_step_factor = 0;  // used only when --held-step-factor is given
  int noslip_iterations = 0;  // used only when --noslip-iterations is given
  double impratio = 0.0;      // used only when --impratio is given
  double min_slab = 0.0;      // used only when --min-slab is given
  double dent_tolerance = 0.0;  // used only when --dent-tolerance is given
  bool no_tip_slab = false;
  double slip_limit = 2.0;
  double rotation_limit = 2.0;
  bool chosen_only = false;
  bool find_grip_force = false;
  int sample = 0;
  std::uint64_t seed = 0;  // used only when --seed is given
  bool no_report = false;
  bool quiet = false;
  std::string write_mjcf;
  std::vector<std::string> agreement_of;
  std::string agreement_json;
};

}  // namespace

void add_validate_command(CLI::App& app) {
  auto a = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Try a design run's chosen fingers in MuJoCo: the chosen, best-ε and worst grasp of every part (and a seeded "
                  "sample with --sample), pick-and-place and an offset load, nominal and perturbed as for Q_r, and how "
                  "well each measure predicts the trials (writes validation.json)");
  cmd->add_option("result_dir", a->dir, "the folder of a design run (its result.json and fingerforge.db)");
  cmd->add_option("--db", a->db, "results store (default: result.json's provenance.db, found from RESULT_DIR; it must be inside RESULT_DIR "
                  "unless named here)");
  cmd->add_option("--run", a->run, "run id in the store (default: result.json's)");
  add_threads_option(cmd, a->threads);
  cmd->add_option("--samples", a->samples, "perturbed poses per grasp (default: the run's Q_r k)");
  cmd->add_option("--cycles", a->cycles, "pick-and-place cycles per trial (default 5)");
  CLI::Option* grip = cmd->add_option("--grip-force", a->grip_force,
                                      "grip force per finger, N, for this validation (default: the run's gripper.force, "
                                      "70 unless the job says otherwise: the Franka Hand's continuous force)");
  CLI::Option* torsion = cmd->add_option("--tip-torsion", a->tip_torsion,
                                         "torsional friction at the tips, mm of moment per N of normal force (default: "
                                         "from the tip's line contact, mu * L / 4; 0: point contacts)");
  cmd->add_option("--closing-speed", a->closing_speed, "speed the fingers close at, mm/s (default 50), whatever the grip force");
  CLI::Option* load = cmd->add_option("--load", a->load,
                                      "extra load along -z at the farthest point, N, for this validation (default: the "
                                      "run's hold.load, 5 unless the job says otherwise; 0: none)");
  CLI::Option* step = cmd->add_option("--timestep", a->timestep,
                                      "MuJoCo timestep while the fingers close, settle and release, s (default 0.00025; "
                                      "the contacts' time constant is 2 ms, or 2 timesteps if more)");
  CLI::Option* held = cmd->add_option("--held-step-factor", a->held_step_factor,
                                      "while the part is held and carried the step is this many timesteps, at most half "
                                      "the contacts' time constant (default 4; 1: every phase at --timestep)");
  CLI::Option* noslip = cmd->add_option("--noslip-iterations", a->noslip_iterations,
                                        "MuJoCo's no-slip passes after each step's solver (default 10; 0: none)");
  CLI::Option* impratio = cmd->add_option("--impratio", a->impratio,
                                          "MuJoCo impratio: the friction constraints' stiffness against the normal "
                                          "ones (default 1000)");
  CLI::Option* min_slab = cmd->add_option("--min-slab", a->min_slab,
                                          "collision model: mesh vertex levels closer than this share a slab, mm "
                                          "(default 0.25)");
  CLI::Option* dent = cmd->add_option("--dent-tolerance", a->dent_tolerance,
                                      "collision model: a section's reflex vertices shallower than this are filled "
                                      "before its convex pieces are cut, mm (default 0.01)");
  cmd->add_flag("--no-tip-slab", a->no_tip_slab,
                "collision model: cut the tips' heights at the mesh's vertex levels too, as above them (the model "
                "before the tips' slab; default: one slab there, the section at the contact plane)");
  cmd->add_option("--slip-limit", a->slip_limit, "largest drift of the part in the hand, mm (default 2)");
  cmd->add_option("--rotation-limit", a->rotation_limit, "largest rotation of the part in the hand, degrees (default 2)");
  cmd->add_flag("--chosen-only", a->chosen_only, "only the chosen grasp of each part");
  cmd->add_flag("--find-grip-force", a->find_grip_force,
                "also find, per grasp, the least grip force per finger (1 to 140 N, to 1 N) at which its nominal "
                "trial holds, starting from the hold LP's F_req (validation.json: least_holding_force)");
  cmd->add_option("--sample", a->sample,
                  "also validate N grasps drawn (seeded, uniformly) from the feasible grasps of the chosen design over "
                  "every part, as role \"sample\", for the agreement of the measures with the trials");
  CLI::Option* seed = cmd->add_option("--seed", a->seed, "seed of --sample's draw and of the bootstrap (default: the run's quality.seed)");
  cmd->add_flag("--no-report", a->no_report, "do not redraw RESULT_DIR/report.html");
  cmd->add_flag("--quiet", a->quiet, "no progress bar and no per-grasp lines: print only where the results went");
  cmd->add_option("--write-mjcf", a->write_mjcf, "also write each part's MuJoCo model (MJCF) into this folder");
  cmd->add_option("--agreement-of", a->agreement_of,
                  "no trials: pool the validation.json of these result folders (or files) and print the agreement "
                  "of the measures with their trials (without RESULT_DIR)");
  cmd->add_option("--agreement-json", a->agreement_json, "with --agreement-of: also write the pooled agreement here");
  cmd->callback([a, grip, load, torsion, step, held, noslip, impratio, min_slab, dent, seed] {
#ifdef FINGERFORGE_HAVE_SIM
#ifdef FINGERFORGE_HAVE_MPI
    cluster::Session* session = cluster::current_session();
    const bool cluster_run = session != nullptr && session->active();
    // Under mpirun only a validation of a run has trials to share: the other ranks do nothing else.
    if (cluster_run && session->rank() > 0 && (!a->agreement_of.empty() || a->dir.empty())) return;
#endif
    if (!a->agreement_of.empty()) {
      if (!a->dir.empty()) throw InputError("--agreement-of pools validations already made: give no RESULT_DIR with it");
      std::vector<std::filesystem::path> files(a->agreement_of.begin(), a->agreement_of.end());
      const nlohmann::json ag = sim::pooled_agreement(files, 2000, seed->count() > 0 ? std::optional<std::uint64_t>(a->seed) : std::nullopt);
      std::printf("%s", sim::agreement_text(ag).c_str());
      if (!a->agreement_json.empty()) {
        write_file(a->agreement_json, ag.dump(2) + "\n");
        std::printf("agreement in %s\n", a->agreement_json.c_str());
      }
      return;
    }
    if (a->dir.empty()) throw InputError("validate: RESULT_DIR is required (the folder of a design run)");
    if (a->threads < 0) throw InputError("--threads: expected a number of threads ≥ 1 (0: all cores)");
    sim::ValidationOptions o;
    o.threads = a->threads;
#ifdef FINGERFORGE_HAVE_MPI
    // mpirun -n N (docs/scaling.md): ranks 1 … N−1 run rank 0's trials and print nothing.
    std::unique_ptr<cluster::ClusterTrialExecutor> executor;
    if (cluster_run) {
      if (session->rank() > 0) {
        cluster::serve_trials(*session, a->threads);
        return;
      }
      executor = std::make_unique<cluster::ClusterTrialExecutor>(*session, nullptr);
      o.executor = executor.get();
    }
#endif
    if (!a->db.empty()) o.db = a->db;
    if (a->run != 0) o.run_id = a->run;
    if (a->samples >= 0) o.settings.samples = a->samples;
    o.settings.chosen_only = a->chosen_only;
    o.settings.find_grip_force = a->find_grip_force;
    if (a->sample < 0) throw InputError("--sample: expected a number of grasps ≥ 0");
    o.settings.sample = a->sample;
    if (seed->count() > 0) o.settings.sample_seed = a->seed;
    o.settings.trial.cycles = a->cycles;
    if (load->count() > 0) o.settings.load = a->load;
    o.settings.trial.slip_limit = a->slip_limit;
    o.settings.trial.rotation_limit = a->rotation_limit;
    if (grip->count() > 0) o.settings.grip_force = a->grip_force;
    if (torsion->count() > 0) o.settings.physics.tip_torsion = a->tip_torsion;
    o.settings.physics.closing_speed = a->closing_speed;
    if (step->count() > 0) {
      o.settings.physics.timestep = a->timestep;
      if (a->timestep * 2 > o.settings.physics.contact_time_constant) o.settings.physics.contact_time_constant = 2 * a->timestep;
    }
    if (held->count() > 0) o.settings.physics.held_step_factor = a->held_step_factor;
    if (noslip->count() > 0) o.settings.physics.noslip_iterations = a->noslip_iterations;
    if (impratio->count() > 0) o.settings.physics.friction_impedance_ratio = a->impratio;
    if (a->no_tip_slab) o.settings.collision.tip_slab = false;
    if (min_slab->count() > 0) {
      o.settings.collision.decomposition.min_slab = a->min_slab;
      o.settings.collision.decomposition.max_slab = std::max(o.settings.collision.decomposition.max_slab, a->min_slab);
    }
    if (dent->count() > 0) o.settings.collision.decomposition.dent_tolerance = a->dent_tolerance;
    if (!a->write_mjcf.empty()) o.mjcf_dir = a->write_mjcf;
    ProgressBar bar(a->quiet);
    o.progress = [&bar](std::size_t done, std::size_t total) { bar.update("trials", done, total); };
    const sim::ValidationResult r = sim::validate_run(a->dir, o);
    bar.finish();
    if (!a->quiet) std::printf("%s", sim::validation_summary_text(r).c_str());
    std::printf("stored with run %lld in %s\n", static_cast<long long>(r.run_id), r.db.string().c_str());
    const std::filesystem::path dir = a->dir;
    if (!a->no_report && std::filesystem::exists(dir / "report.html")) {
      std::string line;
      // Redrawn as it was: with figures.pdf when the design run wrote one (--pdf).
      if (write_run_report(r.db, r.run_id, dir, line, std::filesystem::exists(dir / "figures" / "figures.pdf"))) {
        if (!a->quiet) std::printf("%s\n", line.c_str());
      } else {
        std::fprintf(stderr, "warning: %s\n", line.c_str());
      }
    }
#else
    throw InputError("validate: this fingerforge was built without MuJoCo and CGAL; install libmujoco-dev and "
                     "libcgal-dev and rebuild");
#endif
  });
}

}  // namespace fingerforge::cli
