// fingerforge demo: generate the demo parts and run the demo design job on them.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <sstream>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/pipeline/pipeline.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "run_text.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
#include "fingerforge/cad/demo_parts.hpp"
#endif

namespace fingerforge::cli {

grasp::LpBackend lp_backend_arg(const std::string& name);

namespace {

struct DemoArgs {
  std::string out = "demo-out";
  int threads = 0;
  std::string lp = "in-house";
  bool job_only = false;
};

#ifdef FINGERFORGE_HAVE_OCCT
// The demo's gripper, one line (tests drop it to run the job as the paper did: without one).
constexpr const char* kDemoGripper = "gripper: {opening: {min: 0, max: 150}}   # mm, the jaw opening at the contacts";

// The demo job: SPEC's default spaces over the generated parts. The three parts that
// stand in for the paper's Table 2 are read as STEP, the two extra ones as STL, so both
// paths run.
std::string demo_job_yaml(const std::vector<DemoPartFiles>& files) {
  std::ostringstream y;
  y << "# The fingerforge demo job: SPEC's defaults over the generated demo parts.\n"
    << "# Regenerate the parts with: fingerforge parts --out parts\n"
    << "# The paper's housing and cover are 104 mm across at their narrowest, wider than the Franka\n"
    << "# Hand's 80 mm stroke (the physical method's default): the demo names a long-stroke gripper.\n"
    << kDemoGripper << "\n"
    << "parts:\n";
  for (const DemoPartFiles& f : files) {
    const bool step = f.part.paper_object.has_value();
    char mass[32];
    std::snprintf(mass, sizeof mass, "%.1f", f.mass_g);
    y << "  - name: " << f.part.name << "\n"
      << "    file: parts/" << (step ? f.step : f.stl).filename().string() << "\n"
      << "    units: mm\n"
      << "    mass: " << mass << "            # g, PLA at " << f.part.density_g_per_cm3 << " g/cm3\n"
      << "    friction: " << f.part.friction << "\n";
  }
  return y.str();
}
#endif

}  // namespace

std::string write_demo_job(const std::filesystem::path& dir, std::size_t* parts) {
#ifdef FINGERFORGE_HAVE_OCCT
  const auto files = write_demo_parts(dir / "parts", DemoPartOptions{});
  if (parts) *parts = files.size();
  const std::filesystem::path job_path = dir / "demo.yaml";
  write_file(job_path, demo_job_yaml(files));
  return job_path.string();
#else
  (void)dir;
  (void)parts;
  throw InputError("the demo parts need OpenCASCADE: install libocct-*-dev and rebuild");
#endif
}

namespace {

void run_demo(const DemoArgs& a) {
#ifdef FINGERFORGE_HAVE_OCCT
  namespace fs = std::filesystem;
  const fs::path out = a.out;
  ensure_output_dir(out);
  std::size_t parts = 0;
  const fs::path job_path = write_demo_job(out, &parts);
  std::printf("generated %zu demo parts in %s\n", parts, (out / "parts").string().c_str());
  if (a.job_only) {  // e.g. to run it on a cluster: mpirun -n N fingerforge design OUT/demo.yaml
    std::printf("the demo job in %s\n", job_path.string().c_str());
    return;
  }
  const Job job = read_job(job_path);
  PipelineOptions po;
  po.design.out_dir = out;
  po.design.threads = a.threads;
  po.design.lp = lp_backend_arg(a.lp);
  ProgressBar bar;
  po.design.progress = [&bar](const char* stage, std::size_t done, std::size_t total) { bar.update(stage, done, total); };
  const PipelineResult res = run_job(job, po, [&](const PipelineEvent& e) {
    using K = PipelineEvent::Kind;
    const DesignRun& run = *e.run;
    switch (e.kind) {
      case K::designed:
        bar.finish();
        for (const Warning& w : run.warnings) std::fprintf(stderr, "warning: %s\n", w.message.c_str());
        print_part_warnings(run);
        std::printf("%s", summary_text(run).c_str());
        break;
      case K::removed:
        note_removed(e.removed, false);
        if (!e.first) break;
        std::printf("tables and result.json in %s, job in %s (%.2f s)\n", out.string().c_str(),
                    job_path.string().c_str(), run.times.total_s);
        if (run.result.chosen) {
          const std::size_t di = *run.result.chosen;
          std::printf("demo result: the fingertip with d_f = %g mm grasps all %zu demo parts, FS = %.4f\n",
                      run.result.designs[di].d_f, run.parts.size(), run.result.summaries[di].score);
        } else {
          std::printf("demo result: no fingertip design grasps all %zu demo parts\n", run.parts.size());
        }
        break;
      case K::fingers:
      case K::report: print_stage_line(e, false); break;
      case K::validated:
      case K::verified: break;  // the demo neither validates nor verifies
    }
  });
  if (!res.run.result.chosen) throw ExitStatus{kExitNoFeasibleDesign};
#else
  (void)a;
  refuse_without_occt("demo", "generates the demo parts");
#endif
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto a = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand("demo", "Generate the demo parts and run the demo design job on them");
  cmd->add_option("--out", a->out, "output folder (default: demo-out)");
  add_threads_option(cmd, a->threads);
  add_lp_option(cmd, a->lp);
  cmd->add_flag("--job-only", a->job_only,
                "only write the demo parts and the demo job (OUT/demo.yaml), to run it yourself, e.g. with "
                "mpirun -n N fingerforge design OUT/demo.yaml");
  cmd->callback([a] { run_demo(*a); });
}

}  // namespace fingerforge::cli
