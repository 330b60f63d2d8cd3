// Tip-line queries: the exact cross-section (kept) against Embree 3 and brute force
// (issue 4 item 1: "measure which is faster and keep one"). The part is the demo housing.
//   build/dev/bench/contact_bench --benchmark_min_time=0.2
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "fingerforge/cad/demo_parts.hpp"
#include "fingerforge/contact/ray_mesh.hpp"
#include "fingerforge/contact/section.hpp"
#include "fingerforge/part/part.hpp"

#ifdef FINGERFORGE_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace ff = fingerforge;

namespace {

struct Fixture {
  ff::Part part;
  double z_c = 0;
  ff::Section section;
  ff::SectionIndex index;
  std::vector<double> laterals;  // the demo grid's lateral offsets of one θ
  Fixture() {
    const auto dir = std::filesystem::temp_directory_path() / "fingerforge-contact-bench";
    ff::DemoPartOptions opt;
    opt.names = {"housing"};
    const auto files = ff::write_demo_parts(dir, opt);
    part = ff::load_part(files[0].stl, ff::LoadOptions{});
    z_c = part.z_top - 5;
    section = ff::cross_section(part.mesh_O, z_c);
    index = ff::SectionIndex(section);
    for (int y = -10; y <= 10; ++y) {
      laterals.push_back(y);
      for (int d = 5; d <= 33; d += 2) {
        laterals.push_back(y + d / 2.0);
        laterals.push_back(y - d / 2.0);
      }
    }
    std::sort(laterals.begin(), laterals.end());
    laterals.erase(std::unique(laterals.begin(), laterals.end()), laterals.end());
  }
};

Fixture& fx() {
  static Fixture f;
  return f;
}

void BM_CrossSection(benchmark::State& st) {
  Fixture& f = fx();
  for (auto _ : st) benchmark::DoNotOptimize(ff::cross_section(f.part.mesh_O, f.z_c));
  st.counters["triangles"] = static_cast<double>(f.part.mesh_O.triangles.size());
  st.counters["segments"] = static_cast<double>(f.section.segments.size());
}
BENCHMARK(BM_CrossSection);

// One θ of the grid: sort the section once, then every lateral offset of the demo grid.
void BM_SectionOneTheta(benchmark::State& st) {
  Fixture& f = fx();
  double th = 0;
  for (auto _ : st) {
    const ff::OrientedSection os(f.section, th);
    for (double l : f.laterals) benchmark::DoNotOptimize(os.hits(l));
    th += 0.1;
  }
  st.counters["lines/s"] = benchmark::Counter(static_cast<double>(st.iterations() * f.laterals.size()),
                                              benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SectionOneTheta);

// Single lines at arbitrary θ (Q_r's perturbed poses).
void BM_SectionIndexLine(benchmark::State& st) {
  Fixture& f = fx();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-15, 15);
  for (auto _ : st) benchmark::DoNotOptimize(f.index.hits(ut(rng), ul(rng)));
  st.counters["lines/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SectionIndexLine);

void BM_BruteForceLine(benchmark::State& st) {
  Fixture& f = fx();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-15, 15);
  for (auto _ : st) {
    const double th = ut(rng), l = ul(rng);
    const ff::Vec3 x(std::cos(th), std::sin(th), 0), y(-std::sin(th), std::cos(th), 0);
    benchmark::DoNotOptimize(ff::extreme_hits_bruteforce(f.part.mesh_O, l * y + ff::Vec3(0, 0, f.z_c), x));
  }
  st.counters["lines/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BruteForceLine);

#ifdef FINGERFORGE_HAVE_EMBREE
// Embree's float queries alone — a lower bound for an Embree path, which would still have
// to decide s, the face and the edge rule in double (SPEC §3).
struct EmbreeScene {
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene scene = rtcNewScene(device);
  double reach = 0;
  explicit EmbreeScene(const ff::TriangleMesh& m) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), m.vertices.size()));
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(m.vertices[i][k]);
      reach = std::max(reach, m.vertices[i].norm());
    }
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), m.triangles.size()));
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) t[3 * i + k] = m.triangles[i][k];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
  }
  ~EmbreeScene() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
  float first(const ff::Vec3& o, const ff::Vec3& d) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh{};
    rh.ray.org_x = static_cast<float>(o.x()), rh.ray.org_y = static_cast<float>(o.y()), rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x()), rh.ray.dir_y = static_cast<float>(d.y()), rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = 0, rh.ray.tfar = INFINITY, rh.ray.mask = 0xFFFFFFFF;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &ctx, &rh);
    return rh.ray.tfar;
  }
};

void BM_EmbreeLine(benchmark::State& st) {
  Fixture& f = fx();
  static EmbreeScene es(f.part.mesh_O);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ut(0, 2 * M_PI), ul(-15, 15);
  for (auto _ : st) {
    const double th = ut(rng), l = ul(rng);
    const ff::Vec3 x(std::cos(th), std::sin(th), 0), y(-std::sin(th), std::cos(th), 0);
    const ff::Vec3 base = l * y + ff::Vec3(0, 0, f.z_c);
    const double R = es.reach + 1;
    benchmark::DoNotOptimize(es.first(base - R * x, x));  // first hit, from the finger-1 side
    benchmark::DoNotOptimize(es.first(base + R * x, -x));  // last hit, from the finger-2 side
  }
  st.counters["lines/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EmbreeLine);
#endif

}  // namespace

BENCHMARK_MAIN();
