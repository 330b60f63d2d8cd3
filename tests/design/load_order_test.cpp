// The parts of a design run are loaded the likely slowest first (a STEP part before the
// meshes, then larger files first) and prepared with their section, sweep and load points
// built side by side (issue 16). Neither may change a part or a result: checked on the
// corpus job of docs/performance.md's issue-16 figures (a STEP nut last in the job), against
// one thread and against the job in the reverse order.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fingerforge/contact/finger_sweep.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

struct Corpus3 {
  fs::path block, can, nut;
};

Job corpus_job(const Corpus3& c, bool reversed) {
  std::vector<std::string> parts = {
      "  - {name: block, file: '" + c.block.string() + "', units: m, mass: 400}\n",
      "  - {name: can, file: '" + c.can.string() + "', units: m, mass: 350}\n",
      "  - {name: nut, file: '" + c.nut.string() + "', up: +y, mass: 190}\n"};
  if (reversed) std::reverse(parts.begin(), parts.end());
  std::string yaml =
      "method: physical\n"
      "grasp_space: {theta: {from: 0, to: 3.1, step: 0.25}, y_o: {from: -8, to: 8, step: 4}}\n"
      "finger: {d_f: [10, 20]}\n"
      "parts:\n";
  for (const std::string& p : parts) yaml += p;
  return parse_job(yaml, "three.yaml", fs::temp_directory_path());
}

DesignRun run(const Job& job, int threads, const fs::path& out) {
  DesignRunOptions o;
  o.threads = threads;
  o.out_dir = out;
  return run_design(job, o);
}

const PreparedPart& by_name(const DesignRun& r, const std::string& name) {
  for (const PreparedPart& p : r.parts) {
    if (p.spec.name == name) return p;
  }
  throw std::runtime_error("no part " + name);
}

// Everything the search reads of a prepared part, compared bit for bit.
void expect_same_part(const PreparedPart& a, const PreparedPart& b, const std::string& where) {
  ASSERT_EQ(a.part.mesh_O.vertices.size(), b.part.mesh_O.vertices.size()) << where;
  ASSERT_EQ(a.part.mesh_O.triangles.size(), b.part.mesh_O.triangles.size()) << where;
  for (std::size_t i = 0; i < a.part.mesh_O.vertices.size(); ++i) {
    ASSERT_EQ(a.part.mesh_O.vertices[i], b.part.mesh_O.vertices[i]) << where << ", vertex " << i;
  }
  for (std::size_t i = 0; i < a.part.mesh_O.triangles.size(); ++i) {
    ASSERT_EQ(a.part.mesh_O.triangles[i], b.part.mesh_O.triangles[i]) << where << ", triangle " << i;
  }
  EXPECT_EQ(a.z_c, b.z_c) << where;
  ASSERT_EQ(a.section.segments.size(), b.section.segments.size()) << where;
  EXPECT_GT(a.section.segments.size(), 20u) << where;
  for (std::size_t i = 0; i < a.section.segments.size(); ++i) {
    EXPECT_EQ(a.section.segments[i].a, b.section.segments[i].a) << where << ", segment " << i;
    EXPECT_EQ(a.section.segments[i].b, b.section.segments[i].b) << where << ", segment " << i;
  }
  for (const double theta : {0.0, 0.7, 2.9}) {
    for (const double l : {-10.0, 0.0, 6.0}) {
      const LineHits ha = a.section_index.hits(theta, l), hb = b.section_index.hits(theta, l);
      EXPECT_EQ(ha.first.hit, hb.first.hit) << where;
      EXPECT_EQ(ha.first.s, hb.first.s) << where;
      EXPECT_EQ(ha.last.s, hb.last.s) << where;
      const SweepExtent ea = sweep_extent(a.sweep, theta, l - 40, l + 40);
      const SweepExtent eb = sweep_extent(b.sweep, theta, l - 40, l + 40);
      ASSERT_TRUE(ea.any) << where;
      EXPECT_EQ(ea.min_s, eb.min_s) << where;
      EXPECT_EQ(ea.max_s, eb.max_s) << where;
    }
  }
  ASSERT_TRUE(a.load_points && b.load_points) << where;
}

nlohmann::json without_provenance(const DesignRun& r) {
  nlohmann::json j = result_json(r);
  j.erase("provenance");
  return j;
}

TEST(DesignRunLoad, SlowestFirstAndSideBySideChangeNoPartAndNoResult) {
  if (!cad_import_available()) GTEST_SKIP() << "built without OpenCASCADE";
  FF_CORPUS_FILE_OR_SKIP(block, "ycb-kwonathan-ycb_urdfs/036_wood_block.stl");
  FF_CORPUS_FILE_OR_SKIP(can, "ycb-eleramp-pybullet-object-models/YcbTomatoSoupCan.obj");
  FF_CORPUS_FILE_OR_SKIP(nut, "debian-occt-misc/Pump_Nut.step");
  const Corpus3 c{block, can, nut};
  test::TempDir tmp("ff-load-order");
  const DesignRun two = run(corpus_job(c, false), 2, tmp / "two");
  const DesignRun one = run(corpus_job(c, false), 1, tmp / "one");
  const DesignRun reversed = run(corpus_job(c, true), 2, tmp / "reversed");
  // The job's order is kept: the parts' slots, and what result.json says of them.
  ASSERT_EQ(two.parts.size(), 3u);
  EXPECT_EQ(two.parts[0].spec.name, "block");
  EXPECT_EQ(two.parts[2].spec.name, "nut");
  EXPECT_EQ(reversed.parts[0].spec.name, "nut");
  EXPECT_EQ(two.parts[2].part.format, FileFormat::step);
  EXPECT_EQ(two.parts[2].part.mesh_O.triangles.size(), 17632u);  // the nut at the default deflections
  for (const std::string name : {"block", "can", "nut"}) {
    expect_same_part(by_name(two, name), by_name(one, name), name + ", 2 threads against 1");
    expect_same_part(by_name(two, name), by_name(reversed, name), name + ", the job reversed");
  }
  EXPECT_EQ(without_provenance(two), without_provenance(one));
  EXPECT_EQ(two.result.stats.lp_solves, one.result.stats.lp_solves);
  EXPECT_GT(two.result.stats.lp_solves, 100u);
}

}  // namespace
}  // namespace fingerforge
