// The demo parts (issue 2 item 4, item 11's STEP-vs-STL agreement): valid solids of the
// intended size, re-imported STEP and parsed STL that agree with the exact solid and
// with each other, a manifest, reproducible bytes, and `fingerforge parts`.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cad_test_util.hpp"
#include "fingerforge/cad/demo_parts.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/part/part.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/files_once.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using test::check_edges;

// Written once for the whole suite (about a second): the tests below read from here.
class DemoFiles : public test::FilesOnceTest<DemoFiles, std::vector<DemoPartFiles>> {
 public:
  static constexpr const char* kTag = "ff-demo";
  static std::vector<DemoPartFiles> write(const fs::path& dir) { return write_demo_parts(dir, DemoPartOptions{}); }
};

TEST(DemoCatalogue, NamesAndLookup) {
  const std::vector<std::string> expected = {"housing", "cover", "skew_plate", "clip", "rosette"};
  EXPECT_EQ(demo_part_names(), expected);
  EXPECT_EQ(demo_parts().size(), expected.size());
  for (const auto& p : demo_parts()) {
    EXPECT_DOUBLE_EQ(p.friction, 0.6);
    EXPECT_DOUBLE_EQ(p.density_g_per_cm3, kDemoDensityPla_g_per_cm3);
    EXPECT_FALSE(p.description.empty());
  }
  EXPECT_EQ(demo_part("cover").paper_object, 2);
  try {
    (void)demo_part("gearbox");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "demo part 'gearbox': unknown; the demo parts are housing, cover, skew_plate, clip, rosette");
  }
}

// Each part is one valid solid (BRepCheck_Analyzer) whose box is within 3 mm of its
// target (Table 2's for the first three), standing on z = 0 with a flat top.
TEST(DemoSolids, ValidAndOfTheTargetSize) {
  for (const DemoPart& part : demo_parts()) {
    SCOPED_TRACE(part.name);
    const DemoSolidInfo s = demo_solid_info(part.name);
    EXPECT_TRUE(s.valid);
    EXPECT_EQ(s.solids, 1u);
    const Vec3 ext = s.bbox_mm.extents();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ext[k], part.nominal_size_mm[k], 3.0) << "axis " << k;
    EXPECT_NEAR(s.bbox_mm.min.z(), 0.0, 1e-6);
    EXPECT_NEAR(s.top_z_mm, part.nominal_size_mm.z(), 1e-6);
    EXPECT_GT(s.volume_mm3, 0.0);
    // The file origin is a datum, not the centre of mass, so framing has work to do.
    EXPECT_GT(s.com_mm.norm(), 1.0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(s.com_mm[k], s.bbox_mm.min[k]);
      EXPECT_LT(s.com_mm[k], s.bbox_mm.max[k]);
    }
  }
  const double paper_box[3][3] = {{104, 147, 28}, {104, 103, 31}, {69, 48, 10}};
  const char* names[3] = {"housing", "cover", "skew_plate"};
  for (int i = 0; i < 3; ++i) {
    const Vec3 ext = demo_solid_info(names[i]).bbox_mm.extents();
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(ext[k], paper_box[i][k], 3.0) << names[i] << " axis " << k;
  }
}

// In PLA the stand-ins for the paper's objects weigh what Table 2 says, within 5 %.
TEST(DemoSolids, PlaMassesNearThePapersWeights) {
  for (const DemoPart& part : demo_parts()) {
    if (!part.paper_mass_g) continue;
    const double mass = demo_solid_info(part.name).volume_mm3 * 1e-3 * part.density_g_per_cm3;
    EXPECT_NEAR(mass, *part.paper_mass_g, 0.05 * *part.paper_mass_g) << part.name;
  }
}

TEST_F(DemoFiles, WritesStepStlAndManifest) {
  ASSERT_EQ(files_->size(), 5u);
  for (const DemoPartFiles& f : *files_) {
    EXPECT_TRUE(fs::is_regular_file(f.step)) << f.step;
    EXPECT_TRUE(fs::is_regular_file(f.stl)) << f.stl;
    EXPECT_EQ(f.step.parent_path(), dir_->path());
    EXPECT_EQ(f.step.filename().string(), f.part.name + ".step");
    EXPECT_NEAR(f.mass_g, f.solid.volume_mm3 * 1e-3 * f.part.density_g_per_cm3, 1e-9);
    const std::string head = read_file_bytes(f.step).substr(0, 600);
    EXPECT_NE(head.find("AUTOMOTIVE_DESIGN"), std::string::npos) << head;  // AP214
    EXPECT_NE(head.find("'2024-01-01T00:00:00'"), std::string::npos) << head;
  }
}

// The written STEP re-imports to the exact solid's volume (BRepGProp) within 0.1 %,
// as one closed body in mm.
TEST_F(DemoFiles, StepReimportsToTheSolidsVolume) {
  for (const DemoPartFiles& f : *files_) {
    SCOPED_TRACE(f.part.name);
    const RawGeometry g = read_step(f.step, ReadOptions{});
    EXPECT_EQ(g.bodies, 1u);
    EXPECT_TRUE(g.units_in_mm);
    EXPECT_TRUE(g.warnings.empty());
    EXPECT_TRUE(check_edges(g.mesh).closed());
    const MassProperties mp = mass_properties(g.mesh);
    EXPECT_NEAR(mp.volume, f.solid.volume_mm3, 1e-3 * f.solid.volume_mm3);
    EXPECT_LT((mp.com - f.solid.com_mm).norm(), 0.01);
    const Box3 b = bounding_box(g.mesh.vertices);
    EXPECT_LT((b.min - f.solid.bbox_mm.min).cwiseAbs().maxCoeff(), 0.06);
    EXPECT_LT((b.max - f.solid.bbox_mm.max).cwiseAbs().maxCoeff(), 0.06);
  }
}

TEST_F(DemoFiles, StlParses) {
  for (const DemoPartFiles& f : *files_) {
    SCOPED_TRACE(f.part.name);
    const RawGeometry g = parse_stl(read_file_bytes(f.stl), f.stl.string());
    EXPECT_EQ(g.mesh.triangles.size(), f.stl_triangles);
    EXPECT_FALSE(g.units_in_mm);  // STL has no units
  }
}

// Issue 2 item 11: STEP and STL written from the same part agree through the whole
// loading pipeline: volume within 0.1 %, COM within 0.01 mm (and z_top, the box).
TEST_F(DemoFiles, StepAndStlAgree) {
  for (const DemoPartFiles& f : *files_) {
    SCOPED_TRACE(f.part.name);
    const Part a = load_part(f.step, LoadOptions{});
    const Part b = load_part(f.stl, LoadOptions{});
    EXPECT_TRUE(a.validation.volume_trustworthy());
    EXPECT_TRUE(b.validation.volume_trustworthy());
    EXPECT_NEAR(a.mass.volume, b.mass.volume, 1e-3 * a.mass.volume);
    EXPECT_LT((a.com_file_mm - b.com_file_mm).norm(), 0.01);
    EXPECT_NEAR(a.z_top, b.z_top, 0.01);
    EXPECT_LT((a.bbox_O.extents() - b.bbox_O.extents()).cwiseAbs().maxCoeff(), 0.01);
    // and both agree with the exact solid
    EXPECT_NEAR(a.mass.volume, f.solid.volume_mm3, 1e-3 * f.solid.volume_mm3);
    EXPECT_LT((a.com_file_mm - f.solid.com_mm).norm(), 0.01);
    EXPECT_EQ(a.bodies, 1u);
  }
}

TEST_F(DemoFiles, ManifestDescribesEveryPart) {
  std::ifstream in(dir_->path() / kDemoManifestName);
  ASSERT_TRUE(in) << "no manifest.json";
  const nlohmann::json m = nlohmann::json::parse(in);
  EXPECT_DOUBLE_EQ(m.at("material").at("density_g_per_cm3").get<double>(), 1.24);
  EXPECT_DOUBLE_EQ(m.at("tessellation").at("chordal_deflection_mm").get<double>(), 0.05);
  const auto& parts = m.at("parts");
  ASSERT_EQ(parts.size(), files_->size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& p = parts[i];
    const DemoPartFiles& f = (*files_)[i];
    EXPECT_EQ(p.at("name").get<std::string>(), f.part.name);
    EXPECT_EQ(p.at("step").get<std::string>(), f.part.name + ".step");
    EXPECT_EQ(p.at("stl").get<std::string>(), f.part.name + ".stl");
    EXPECT_FALSE(p.at("description").get<std::string>().empty());
    EXPECT_DOUBLE_EQ(p.at("friction").get<double>(), 0.6);
    EXPECT_NEAR(p.at("volume_mm3").get<double>(), f.solid.volume_mm3, 1e-3);
    EXPECT_NEAR(p.at("mass_g").get<double>(), f.mass_g, 0.006);
    EXPECT_NEAR(p.at("mass_g").get<double>(),
                p.at("volume_mm3").get<double>() * 1e-3 * p.at("density_g_per_cm3").get<double>(), 0.01);
    EXPECT_EQ(p.at("bbox_mm").at("size").size(), 3u);
    EXPECT_EQ(p.at("stl_triangles").get<std::size_t>(), f.stl_triangles);
  }
  EXPECT_EQ(parts[0].at("paper_mass_g").get<double>(), 300.0);
  EXPECT_TRUE(parts[3].at("paper_object").is_null());
}

// Same inputs, same bytes: STEP (fixed header), STL (serial meshing) and manifest.
TEST_F(DemoFiles, ReproducibleBytes) {
  test::TempDir again("ff-demo2");
  const auto second = write_demo_parts(again.path(), DemoPartOptions{});
  ASSERT_EQ(second.size(), files_->size());
  std::vector<std::string> names = {kDemoManifestName};
  for (const DemoPartFiles& f : *files_) {
    names.push_back(f.step.filename().string());
    names.push_back(f.stl.filename().string());
  }
  for (const std::string& n : names) {
    const std::string a = read_file_bytes(dir_->path() / n);
    const std::string b = read_file_bytes(again.path() / n);
    EXPECT_FALSE(a.empty()) << n;
    EXPECT_TRUE(a == b) << n << " differs between two writes";
  }
}

TEST(DemoWriteErrors, BadOutputAndOptions) {
  test::TempDir tmp("ff-demo-err");
  test::write_text(tmp / "file", "x");
  try {
    (void)write_demo_parts(tmp / "file" / "sub", DemoPartOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((tmp / "file" / "sub").string() + ": cannot create the output folder"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)write_demo_parts(tmp / "file", DemoPartOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)write_demo_parts(tmp / "out", DemoPartOptions{{"nope"}, ReadOptions{}}), InputError);
  DemoPartOptions bad;
  bad.tessellation.chordal_deflection_mm = -1;
  EXPECT_THROW((void)write_demo_parts(tmp / "out", bad), InputError);
  EXPECT_FALSE(fs::exists(tmp / "out")) << "nothing is written for bad options";
}

TEST(DemoCli, PartsCommandWritesTheSet) {
  test::TempDir tmp("ff-cli-parts");
  const fs::path out = tmp / "parts";
  const test::CommandResult r = test::run_fingerforge("parts --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::istringstream lines(r.out);
  std::vector<std::string> got;
  for (std::string line; std::getline(lines, line);) got.push_back(line);
  ASSERT_EQ(got.size(), 6u) << r.out;
  const auto names = demo_part_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(got[i].rfind(names[i], 0), 0u) << got[i];
    EXPECT_NE(got[i].find("mass"), std::string::npos) << got[i];
  }
  EXPECT_EQ(got.back(), "wrote 5 demo parts to " + out.string());
  EXPECT_TRUE(fs::is_regular_file(out / "manifest.json"));
  EXPECT_TRUE(fs::is_regular_file(out / "housing.step"));

  const test::CommandResult only = test::run_fingerforge("parts --out '" + (tmp / "two").string() + "' --only clip,cover");
  ASSERT_EQ(only.exit_code, 0) << only.err;
  EXPECT_NE(only.out.find("wrote 2 demo parts"), std::string::npos) << only.out;
}

TEST(DemoCli, PartsCommandRefusesAnOutputBelowAFile) {
  test::TempDir tmp("ff-cli-parts");
  test::write_text(tmp / "file", "x");
  const test::CommandResult r = test::run_fingerforge("parts --out '" + (tmp / "file" / "sub").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot create the output folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  const test::CommandResult bad = test::run_fingerforge("parts --out '" + (tmp / "x").string() + "' --only gearbox");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown; the demo parts are"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace fingerforge
