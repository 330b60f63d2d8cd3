// Grasp analysis per contact set (issue 3 item 10): grasp matrix, SVD, Q_fc with each LP
// solver, Q_com, Q_v, ε, and all measures together. Instances: a fixed seeded mixture of
// contact sets (force closure and not), cycled so that no branch predictor learns one input.
// How to run and the recorded figures: docs/performance.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <cmath>
#include <random>
#include <vector>

#include "fingerforge/grasp/quality.hpp"
#include "../src/grasp/lp_backends.hpp"  // the literal-form Clp (one plain run), for comparison

namespace {

using namespace fingerforge;
using namespace fingerforge::grasp;

constexpr double kMu = 0.6;

struct Instance {
  ContactSet contacts;
  GraspMatrix G;
  GraspSvd svd;
};

// Contacts on a 10–20 mm part, normals pointing roughly inwards with noise: about half are
// force closure at µ = 0.6.
const std::vector<Instance>& instances() {
  static const std::vector<Instance> set = [] {
    std::mt19937_64 rng(20240503);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    std::vector<Instance> out(512);
    for (auto& inst : out) {
      for (auto& c : inst.contacts) {
        c.p_O = Vec3(15.0 * uni(rng), 15.0 * uni(rng), 3.0 * uni(rng));
        const Vec3 noise(gauss(rng), gauss(rng), gauss(rng));
        c.n_O = (-Vec3(c.p_O.x(), c.p_O.y(), 0.0).normalized() + 0.15 * noise).normalized();
      }
      inst.G = grasp_matrix(inst.contacts);
      inst.svd = decompose(inst.G);
    }
    return out;
  }();
  return set;
}

const QualityModel& model() {
  static const QualityModel m = [] {
    QualityModelSettings s;
    s.mu = kMu;
    s.bbox = Vec2(30.0, 30.0);
    s.d_f_max = 33.0;
    return QualityModel(s);
  }();
  return m;
}

// Times `f(instance)` over the instances in turn.
template <class F>
void each_instance(benchmark::State& state, const F& f) {
  const auto& set = instances();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(set[i]));
    i = (i + 1) % set.size();
  }
}

void BM_GraspMatrix(benchmark::State& state) {
  each_instance(state, [](const auto& x) { return grasp_matrix(x.contacts); });
}
BENCHMARK(BM_GraspMatrix);

void BM_Svd(benchmark::State& state) {
  each_instance(state, [](const auto& x) { return decompose(x.G); });
}
BENCHMARK(BM_Svd);

void run_lp(benchmark::State& state, std::unique_ptr<LpSolver> solver) {
  const auto& set = instances();
  LpResult r;
  std::size_t i = 0;
  std::size_t closure = 0;
  for (auto _ : state) {
    const LpStatus st = solver->solve(ForceClosureLp{set[i].G, set[i].svd, kMu}, r);
    benchmark::DoNotOptimize(st);
    closure += r.force_closure ? 1 : 0;
    i = (i + 1) % set.size();
  }
  state.counters["fc_share"] = benchmark::Counter(static_cast<double>(closure), benchmark::Counter::kAvgIterations);
}
void BM_QfcInHouse(benchmark::State& state) { run_lp(state, make_lp_solver(LpBackend::in_house)); }
// The reference as used by `--lp clp` and the cross-check: certified, retried when needed.
void BM_QfcClp(benchmark::State& state) { run_lp(state, make_lp_solver(LpBackend::clp)); }
// One plain Clp run on SPEC's literal LP, no certificate: Clp's floor.
void BM_QfcClpSingleRun(benchmark::State& state) { run_lp(state, detail::make_clp_solver(detail::ClpForm::literal)); }
BENCHMARK(BM_QfcInHouse);
BENCHMARK(BM_QfcClp);
BENCHMARK(BM_QfcClpSingleRun);

// Both solvers on the same instances in the same run: the ratio is a counter.
void BM_LpRatio(benchmark::State& state) {
  const auto& set = instances();
  auto ours = make_lp_solver(LpBackend::in_house);
  auto clp = make_lp_solver(LpBackend::clp);
  auto clp_single = detail::make_clp_solver(detail::ClpForm::literal);
  LpResult r;
  double t_ours = 0.0;
  double t_clp = 0.0;
  double t_single = 0.0;
  using clock = std::chrono::steady_clock;
  auto time_all = [&](LpSolver& solver) {
    const auto t0 = clock::now();
    for (const auto& inst : set) benchmark::DoNotOptimize(solver.solve(ForceClosureLp{inst.G, inst.svd, kMu}, r));
    return std::chrono::duration<double, std::micro>(clock::now() - t0).count();
  };
  for (auto _ : state) {
    t_ours += time_all(*ours);
    t_clp += time_all(*clp);
    t_single += time_all(*clp_single);
  }
  const double solves = static_cast<double>(state.iterations()) * static_cast<double>(set.size());
  state.counters["in_house_us"] = t_ours / solves;
  state.counters["clp_us"] = t_clp / solves;
  state.counters["clp_single_us"] = t_single / solves;
  state.counters["clp_over_in_house"] = t_clp / t_ours;
  state.counters["clp_single_over_in_house"] = t_single / t_ours;
}
BENCHMARK(BM_LpRatio)->Unit(benchmark::kMillisecond);

void BM_Qcom(benchmark::State& state) {
  each_instance(state, [](const auto& x) { return q_com(x.svd); });
}
BENCHMARK(BM_Qcom);

void BM_Qv(benchmark::State& state) {
  const double v_std = model().standard_grasp()->v_std;
  each_instance(state, [&](const auto& x) { return q_v(x.svd.volume(), v_std); });
}
BENCHMARK(BM_Qv);

void BM_Epsilon(benchmark::State& state) {
  EpsilonOptions eo;
  eo.cone_edges = static_cast<int>(state.range(0));
  eo.torque_scale = model().epsilon_options()->torque_scale;
  EpsilonResult r;
  each_instance(state, [&](const auto& x) { return ferrari_canny(x.contacts, kMu, eo, r); });
}
BENCHMARK(BM_Epsilon)->Arg(8)->Unit(benchmark::kMicrosecond);

// From contacts to rank, verdict, Q_fc, Q_com and Q_v: what the design search pays per pose.
void run_all(benchmark::State& state, LpBackend backend) {
  const auto& set = instances();
  QualityWorkspace ws(backend);
  QualityRequest req;
  QualityResult res;
  std::size_t i = 0;
  for (auto _ : state) {
    req.contacts = set[i].contacts;
    benchmark::DoNotOptimize(evaluate(model(), ws, req, res));
    i = (i + 1) % set.size();
  }
}
void BM_AllMeasures(benchmark::State& state) { run_all(state, LpBackend::in_house); }
void BM_AllMeasuresClp(benchmark::State& state) { run_all(state, LpBackend::clp); }
BENCHMARK(BM_AllMeasures);
BENCHMARK(BM_AllMeasuresClp);

}  // namespace

BENCHMARK_MAIN();
