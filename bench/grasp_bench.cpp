// Grasp analysis per contact set (issue 3 item 10): grasp matrix, SVD, Q_fc with each LP
// solver, Q_com, Q_v, ε, and all measures together; the hold LP (SPEC §11.3) and the load point. Instances: a fixed seeded mixture of
// contact sets (force closure and not), cycled so that no branch predictor learns one input.
// How to run and the recorded figures: docs/performance.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <cmath>
#include <random>
#include <vector>

#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace {

using namespace fingerforge;
using namespace fingerforge::grasp;

constexpr double kMu = 0.6;

// Three contacts, or four (issue 17 §1's 2 + 2 finger: G 6 × 12) from their own seed.
template <int N>
struct InstanceOf {
  ContactSetOf<N> contacts;
  GraspMatrixOf<N> G;
  GraspSvdOf<N> svd;
};
using Instance = InstanceOf<3>;

// Contacts on a 10–20 mm part, normals pointing roughly inwards with noise: about half are
// force closure at µ = 0.6 with three contacts.
template <int N>
std::vector<InstanceOf<N>> make_instances(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<InstanceOf<N>> out(512);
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
}

const std::vector<Instance>& instances() {
  static const std::vector<Instance> set = make_instances<3>(20240503);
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
void BM_QfcClpSingleRun(benchmark::State& state) { run_lp(state, make_clp_solver(ClpForm::literal)); }
BENCHMARK(BM_QfcInHouse);
BENCHMARK(BM_QfcClp);
BENCHMARK(BM_QfcClpSingleRun);

// Both solvers on the same instances in the same run: the ratio is a counter.
void BM_LpRatio(benchmark::State& state) {
  const auto& set = instances();
  auto ours = make_lp_solver(LpBackend::in_house);
  auto clp = make_lp_solver(LpBackend::clp);
  auto clp_single = make_clp_solver(ClpForm::literal);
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

// Four contacts: the same mixture with a fourth contact.
const std::vector<InstanceOf<4>>& instances4() {
  static const std::vector<InstanceOf<4>> set = make_instances<4>(20261224);
  return set;
}
void BM_Svd4(benchmark::State& state) {
  const auto& set = instances4();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(decompose(set[i].G));
    i = (i + 1) % set.size();
  }
}
BENCHMARK(BM_Svd4);
void run_lp4(benchmark::State& state, std::unique_ptr<LpSolver> solver) {
  const auto& set = instances4();
  LpResult4 r;
  std::size_t i = 0;
  std::size_t closure = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver->solve(ForceClosureLp4{set[i].G, set[i].svd, kMu}, r));
    closure += r.force_closure ? 1 : 0;
    i = (i + 1) % set.size();
  }
  state.counters["fc_share"] = benchmark::Counter(static_cast<double>(closure), benchmark::Counter::kAvgIterations);
}
void BM_Qfc4InHouse(benchmark::State& state) { run_lp4(state, make_lp_solver(LpBackend::in_house)); }
void BM_Qfc4Clp(benchmark::State& state) { run_lp4(state, make_lp_solver(LpBackend::clp)); }
BENCHMARK(BM_Qfc4InHouse);
BENCHMARK(BM_Qfc4Clp);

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

// The hold LP of SPEC §11.3 (grasp/hold.hpp): 512 seeded squeezes of boxes 10–40 mm wide,
// turned about z, with normals tilted by noise, the weight (50–500 g) and a 5 N load at a random
// point of the box; µ = 0.6, m = 8. `torsion`: every contact with 1 mm of torsional friction
// (3m + 2 generators per contact).
std::vector<HoldRequest> hold_instances(double torsion) {
  std::mt19937_64 rng(20241117);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<HoldRequest> out(512);
  for (auto& rq : out) {
    const double a = 10 + 10 * std::abs(u(rng)), d = 5 + 20 * std::abs(u(rng)), theta = 3.14159 * u(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, Vec3::UnitZ()).toRotationMatrix();
    auto tip = [&](const Vec3& p, const Vec3& n, int finger) {
      const Vec3 noisy = (n + 0.1 * Vec3(u(rng), u(rng), u(rng))).normalized();
      rq.contacts.push_back({Contact{R * p, R * noisy}, finger, torsion});
    };
    const double z = 5 * u(rng);
    tip(Vec3(-a, 0, z), Vec3(1, 0, 0), 1);
    tip(Vec3(a, d / 2, z), Vec3(-1, 0, 0), 2);
    tip(Vec3(a, -d / 2, z), Vec3(-1, 0, 0), 2);
    rq.x_g = R * Vec3::UnitX();
    rq.mu = kMu;
    rq.external = weight_and_load(50 + 450 * std::abs(u(rng)), 9.81, 5.0, Vec3(a * u(rng), 2 * a * u(rng), 10 * u(rng)));
  }
  return out;
}

void run_hold(benchmark::State& state, LpBackend backend, double torsion) {
  const std::vector<HoldRequest> set = hold_instances(torsion);
  auto solver = make_hold_solver(backend);
  HoldResult r;
  std::size_t i = 0;
  std::size_t held = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver->solve(set[i], r));
    held += r.holds_at(70.0) ? 1 : 0;
    i = (i + 1) % set.size();
  }
  state.counters["hold_share"] = benchmark::Counter(static_cast<double>(held), benchmark::Counter::kAvgIterations);
}
void BM_HoldInHouse(benchmark::State& state) { run_hold(state, LpBackend::in_house, 0.0); }
void BM_HoldClp(benchmark::State& state) { run_hold(state, LpBackend::clp, 0.0); }
void BM_HoldInHouseTorsion(benchmark::State& state) { run_hold(state, LpBackend::in_house, 1.0); }
void BM_HoldClpTorsion(benchmark::State& state) { run_hold(state, LpBackend::clp, 1.0); }
BENCHMARK(BM_HoldInHouse);
BENCHMARK(BM_HoldClp);
BENCHMARK(BM_HoldInHouseTorsion);
BENCHMARK(BM_HoldClpTorsion);

// The load point for a 100,000-vertex cloud: brute force against the index (built once).
void BM_LoadPoint(benchmark::State& state) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> points;
  while (points.size() < 100000) {
    const Vec3 p(50 * u(rng), 50 * u(rng), 20 * u(rng));
    if (p.head<2>().norm() <= 50) points.push_back(p);
  }
  const LoadPointIndex index(points);
  const std::array<Vec3, 3> tri = {Vec3(-10, 0, 0), Vec3(10, 8, 0), Vec3(10, -8, 0)};
  for (auto _ : state) {
    benchmark::DoNotOptimize(state.range(0) == 0 ? farthest_point(points, tri) : index.farthest(tri));
  }
  state.counters["candidates"] = static_cast<double>(index.candidates());
}
BENCHMARK(BM_LoadPoint)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
