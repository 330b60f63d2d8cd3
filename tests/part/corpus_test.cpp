// Corpus test (issue 2 item 12): every third-party model in ../shared/data/objects either
// loads with sane numbers or is refused with the reason its MANIFEST row predicts. The
// files are read from there and never copied into the repository.
#include <gtest/gtest.h>

#include <optional>
#include <set>

#include <tbb/task_arena.h>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "fingerforge/part/part.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

struct Expectation {
  const char* path;
  LengthUnit units;               // as the MANIFEST believes them
  // Load: the volume (mm³) the MANIFEST measured and a relative tolerance.
  double volume_mm3;
  double rel_tol;
  std::size_t bodies;             // 0: not checked
  Vec3 extents;                   // in the file's axes, mm (up = +z)
  // Refuse: a substring of the reason; nullptr means the file loads.
  const char* refusal;
  const char* warning_code;       // a warning the load must raise, or nullptr
};

// Volumes from the MANIFEST (4 significant digits there, hence ~0.2 %). Extents too, except
// for three STEP files whose MANIFEST boxes are OCCT's loose boxes: screw.step,
// Pump_Nut.step and dm1-id-214.stp carry their tight boxes here (BRepBndLib::AddOptimal).
const Expectation kCorpus[] = {
    {"debian-occt-misc/screw.step", LengthUnit::mm, 3788, 5e-3, 1, {19.84, 20, 42.30}, nullptr, nullptr},
    {"debian-occt-misc/CrankArm.step", LengthUnit::mm, 5.407e4, 5e-3, 2, {154.2, 40.82, 72}, nullptr, nullptr},
    {"debian-occt-misc/Pump_Nut.step", LengthUnit::mm, 2.413e4, 5e-3, 1, {53.13, 15, 59.95}, nullptr, nullptr},
    {"debian-occt-misc/bearing.iges", LengthUnit::mm, 0, 0, 0, {0, 0, 0}, "surfaces", nullptr},
    {"debian-occt-misc/TR12J_OCC64K.stl", LengthUnit::mm, 0, 0, 0, {0, 0, 0}, "6 open boundary edges", nullptr},
    {"debian-occt-misc/sh1.stl", LengthUnit::mm, 1.656e5, 2e-3, 0, {67.5, 74.98, 75}, nullptr, nullptr},
    {"debian-occt-misc/sh2.stl", LengthUnit::mm, 5.4e4, 2e-3, 0, {103.5, 39.9, 80}, nullptr, nullptr},
    {"debian-occt-misc/video_part.stl", LengthUnit::mm, 0, 0, 0, {0, 0, 0}, "244 open boundary edges", nullptr},
    {"debian-occt-misc/motor.stl", LengthUnit::mm, 5.973e5, 2e-3, 0, {209, 95, 188.9}, nullptr, "duplicate_faces"},
    {"stepcode-ap214e3/sg1-c5-214.stp", LengthUnit::mm, 3.559e5, 5e-3, 1, {80, 80, 154}, nullptr, nullptr},
    {"stepcode-ap214e3/as1-oc-214.stp", LengthUnit::mm, 7.645e5, 5e-3, 18, {200, 150, 84}, nullptr, nullptr},
    {"stepcode-ap214e3/dm1-id-214.stp", LengthUnit::mm, 1.091e5, 5e-3, 7, {50, 87, 100}, nullptr, nullptr},
    {"nist-ariac/ariac2021_assembly_pump_collision.stl", LengthUnit::m, 0, 0, 0, {0, 0, 0}, "open boundary edges",
     nullptr},
    {"debian-cgal-data/pinion.off", LengthUnit::mm, 0.821, 2e-3, 0, {1.66, 1.69, 1.77}, nullptr, nullptr},
    // Normalised meshes 1 unit across: read as mm they are under 1.5 mm, hence the warning
    // (issue 13); pinion.off, 1.77 across, is not.
    {"debian-cgal-data/joint.off", LengthUnit::mm, 0.3595, 2e-3, 0, {0.75, 1, 0.954}, nullptr, "units"},
    {"debian-cgal-data/fandisk.off", LengthUnit::mm, 0.1404, 2e-3, 0, {0.921, 0.511, 1}, nullptr, "units"},
    {"ycb-kwonathan-ycb_urdfs/025_mug.stl", LengthUnit::m, 138.1e3, 2e-3, 0, {117, 93.13, 81.3}, nullptr,
     "degenerate_faces"},
    {"ycb-kwonathan-ycb_urdfs/035_power_drill.stl", LengthUnit::m, 580.9e3, 2e-3, 0, {184.2, 187.5, 57.29}, nullptr,
     "degenerate_faces"},
    {"ycb-kwonathan-ycb_urdfs/036_wood_block.stl", LengthUnit::m, 1579e3, 2e-3, 0, {103.9, 103.5, 206}, nullptr,
     nullptr},
    {"ycb-kwonathan-ycb_urdfs/073-a_lego_duplo.ply", LengthUnit::m, 18.12e3, 2e-3, 0, {64.12, 32.52, 23.93}, nullptr,
     nullptr},
    {"ycb-eleramp-pybullet-object-models/YcbTomatoSoupCan.obj", LengthUnit::m, 319.2e3, 2e-3, 0,
     {67.85, 67.75, 102}, nullptr, nullptr},
};

bool has_warning(const Part& p, const std::string& code) {
  for (const Warning& w : p.warnings) {
    if (w.code == code) return true;
  }
  return false;
}

class Corpus : public ::testing::TestWithParam<Expectation> {};

TEST_P(Corpus, LoadsWithSaneNumbersOrIsRefusedForItsReason) {
  const Expectation& e = GetParam();
  FF_CORPUS_FILE_OR_SKIP(file, e.path);
  const FileFormat fmt = format_from_extension(file);
  if ((fmt == FileFormat::step || fmt == FileFormat::iges) && !cad_import_available()) {
    GTEST_SKIP() << "built without OpenCASCADE";
  }
  LoadOptions opt;
  opt.units = e.units;
  opt.units_given = true;
  if (e.refusal != nullptr) {
    try {
      const Part p = load_part(file, opt);
      FAIL() << e.path << " loaded, but its MANIFEST row predicts a refusal (" << e.refusal << ")";
    } catch (const InputError& err) {
      const std::string msg = err.what();
      EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(e.refusal), std::string::npos) << msg;
    }
    return;
  }
  const Part p = load_part(file, opt);
  EXPECT_NEAR(p.mass.volume, e.volume_mm3, e.rel_tol * e.volume_mm3) << e.path;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.bbox_O.extents()[k], e.extents[k], 0.01 * e.extents[k]) << e.path;
  if (e.bodies > 0) {
    EXPECT_EQ(p.bodies, e.bodies) << e.path;
  }
  EXPECT_LT(p.mass.com.norm(), 1e-12);
  EXPECT_GT(p.z_top, 0.0);
  EXPECT_LT(p.bbox_O.min.z(), 0.0);
  EXPECT_TRUE(p.validation.volume_trustworthy());
  if (e.warning_code == nullptr || std::string(e.warning_code) != "units") {
    EXPECT_FALSE(has_warning(p, "units")) << "units stated as the MANIFEST believes them";
  }
  if (e.warning_code != nullptr) {
    EXPECT_TRUE(has_warning(p, e.warning_code)) << e.path;
  }
}

INSTANTIATE_TEST_SUITE_P(Manifest, Corpus, ::testing::ValuesIn(kCorpus), [](const auto& info) {
  return test::test_name(fs::path(info.param.path).filename().string());
});

// OpenCASCADE meshes the faces in parallel (issue 16); the mesh must still be one mesh: the
// same vertices and triangles, bit for bit, on every load and on 1 or 2 threads.
TEST(CorpusMeshing, StepMeshIsTheSameOnEveryLoadAndThreadCount) {
  if (!cad_import_available()) GTEST_SKIP() << "built without OpenCASCADE";
  for (const char* name : {"debian-occt-misc/Pump_Nut.step", "debian-occt-misc/CrankArm.step"}) {
    FF_CORPUS_FILE_OR_SKIP(file, name);
    std::optional<TriangleMesh> first;
    for (const int threads : {1, 2, 2, 1}) {
      tbb::task_arena arena(threads);
      const Part p = arena.execute([&] { return load_part(file, LoadOptions{}); });
      if (!first) {
        first = p.mesh_O;
        EXPECT_GT(first->triangles.size(), 1000u) << name;
        continue;
      }
      ASSERT_EQ(p.mesh_O.vertices.size(), first->vertices.size()) << name << ", " << threads << " threads";
      ASSERT_EQ(p.mesh_O.triangles.size(), first->triangles.size()) << name;
      for (std::size_t i = 0; i < first->vertices.size(); ++i) ASSERT_EQ(p.mesh_O.vertices[i], first->vertices[i]) << name;
      for (std::size_t i = 0; i < first->triangles.size(); ++i) ASSERT_EQ(p.mesh_O.triangles[i], first->triangles[i]) << name;
    }
  }
}

// Metre files read as mm load with a warning that names the likely unit.
TEST(CorpusUnits, MetreFileReadAsMmNamesTheLikelyUnit) {
  FF_CORPUS_FILE_OR_SKIP(file, "ycb-kwonathan-ycb_urdfs/036_wood_block.stl");
  const Part p = load_part(file, LoadOptions{});
  bool found = false;
  for (const Warning& w : p.warnings) {
    if (w.code == "units") {
      found = true;
      EXPECT_NE(w.message.find(": the part is 0.206 mm across; if the file is in metres, set units: m (it would be "
                               "206 mm)"),
                std::string::npos)
          << w.message;
    }
  }
  EXPECT_TRUE(found);
}

// A normalised mesh given a scale (issue 13): CGAL's fandisk, 1 unit across, at 100 mm per
// unit is a 100 mm part with 100³ times the volume, and no longer warns.
TEST(CorpusUnits, NormalisedMeshWithAScale) {
  FF_CORPUS_FILE_OR_SKIP(file, "debian-cgal-data/fandisk.off");
  LoadOptions opt;
  opt.scale = 100;
  const Part p = load_part(file, opt);
  EXPECT_NEAR(p.mass.volume, 0.1404e6, 2e-3 * 0.1404e6);
  const Vec3 want(92.1, 51.1, 100);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.bbox_O.extents()[k], want[k], 0.01 * want[k]);
  EXPECT_FALSE(has_warning(p, "units"));
  // Unscaled, the warning names a unit that would fit.
  const Part raw = load_part(file, LoadOptions{});
  ASSERT_TRUE(has_warning(raw, "units"));
}

// Every file in the corpus folder is covered by the table above, so a new file cannot
// slip in untested.
TEST(CorpusUnits, EveryCorpusFileHasAnExpectation) {
  const auto dir = test::corpus_dir();
  if (!dir) GTEST_SKIP() << "../shared/data/objects is not present: corpus test skipped";
  std::set<std::string> known;
  for (const Expectation& e : kCorpus) known.insert(e.path);
  for (const auto& entry : fs::recursive_directory_iterator(*dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "MANIFEST.md") continue;
    const std::string rel = fs::relative(entry.path(), *dir).generic_string();
    EXPECT_TRUE(known.count(rel)) << rel << " has no row in the corpus test";
  }
}

}  // namespace
}  // namespace fingerforge
