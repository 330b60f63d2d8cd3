// STEP and IGES import (issue 2 items 5, 6; SPEC §1): corpus files with their bodies,
// volumes and closedness; surfaces-only IGES sewn into a solid, or left open with a
// warning; unreadable files refused with the file named; no OCCT chatter on stdout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "cad_test_util.hpp"
#include "fingerforge/cad/demo_parts.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/part/part.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using test::check_edges;

const Warning* find_warning(const Warnings& ws, const std::string& code) {
  for (const Warning& w : ws) {
    if (w.code == code) return &w;
  }
  return nullptr;
}

template <class F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// ---- corpus -------------------------------------------------------------------------

struct CorpusCad {
  const char* path;
  std::size_t bodies;
  double manifest_volume_mm3;  // MANIFEST.md (BRepGProp, 4 significant digits)
  Vec3 extents_mm;             // tight box of the geometry (the mesh's), file axes
};

// The extents are the exact geometry's (BRepBndLib::AddOptimal agrees to 0.01 mm); the
// MANIFEST's boxes for screw, Pump_Nut and dm1 are OCCT's loose boxes, which include
// B-spline poles, and are larger.
const CorpusCad kCorpusCad[] = {
    {"debian-occt-misc/screw.step", 1, 3788, {19.84, 20.0, 42.30}},
    {"debian-occt-misc/CrankArm.step", 2, 5.407e4, {153.9, 40.82, 72.0}},
    {"debian-occt-misc/Pump_Nut.step", 1, 2.413e4, {53.13, 15.0, 59.95}},
    {"stepcode-ap214e3/sg1-c5-214.stp", 1, 3.559e5, {80.0, 80.0, 154.0}},
    {"stepcode-ap214e3/as1-oc-214.stp", 18, 7.645e5, {200.0, 150.0, 84.0}},
    {"stepcode-ap214e3/dm1-id-214.stp", 7, 1.091e5, {50.0, 87.0, 100.0}},
};

class CorpusStep : public ::testing::TestWithParam<CorpusCad> {};

TEST_P(CorpusStep, BodiesVolumeAndClosedMesh) {
  const CorpusCad& c = GetParam();
  FF_CORPUS_FILE_OR_SKIP(file, c.path);

  const RawGeometry g = read_step(file, ReadOptions{});
  EXPECT_TRUE(g.units_in_mm);
  EXPECT_FALSE(g.is_point_cloud);
  EXPECT_EQ(g.bodies, c.bodies) << c.path;
  EXPECT_TRUE(g.warnings.empty()) << g.warnings.front().message;
  const auto edges = check_edges(g.mesh);
  EXPECT_TRUE(edges.closed()) << c.path << ": " << edges.bad << " of " << edges.edges << " edges not used once each way";
  const MassProperties mp = mass_properties(g.mesh);
  EXPECT_NEAR(mp.volume, c.manifest_volume_mm3, 5e-3 * c.manifest_volume_mm3) << c.path;
  const Vec3 ext = bounding_box(g.mesh.vertices).extents();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ext[k], c.extents_mm[k], 0.01 + 1e-3 * c.extents_mm[k]) << c.path << " axis " << k;
}

INSTANTIATE_TEST_SUITE_P(Manifest, CorpusStep, ::testing::ValuesIn(kCorpusCad), [](const auto& info) {
  return test::test_name(fs::path(info.param.path).stem().string());
});

// dm1 declares CENTI-METRE and an INCH conversion unit; its coordinates are inches
// (the largest z is 3.937007874 = 100 mm / 25.4). The part is 50 × 87 × 100 mm.
TEST(CorpusStepUnits, Dm1InchesBecomeMillimetres) {
  FF_CORPUS_FILE_OR_SKIP(file, "stepcode-ap214e3/dm1-id-214.stp");
  const RawGeometry g = read_step(file, ReadOptions{});
  const Box3 b = bounding_box(g.mesh.vertices);
  EXPECT_NEAR(b.max.z(), 100.0, 1e-3);
  EXPECT_NEAR(b.min.z(), 0.0, 1e-3);
}

// An assembly keeps every instance in its placed position: the full load (part model)
// sees one closed part with 18 bodies.
TEST(CorpusStepAssembly, As1LoadsAsOnePart) {
  FF_CORPUS_FILE_OR_SKIP(file, "stepcode-ap214e3/as1-oc-214.stp");
  const Part p = load_part(file, LoadOptions{});
  EXPECT_EQ(p.bodies, 18u);
  EXPECT_TRUE(p.validation.volume_trustworthy());
  EXPECT_NEAR(p.mass.volume, 7.645e5, 5e-3 * 7.645e5);
}

TEST(CorpusIges, BearingIsSewnButStaysOpen) {
  FF_CORPUS_FILE_OR_SKIP(file, "debian-occt-misc/bearing.iges");
  const RawGeometry g = read_iges(file, ReadOptions{});
  EXPECT_TRUE(g.units_in_mm);
  EXPECT_EQ(g.bodies, 1u);
  const Warning* w = find_warning(g.warnings, "sewn");
  ASSERT_NE(w, nullptr);
  EXPECT_NE(w->message.find(file.string()), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("only surfaces (213 faces, no solid)"), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("25 free edges"), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("stayed open"), std::string::npos) << w->message;
  EXPECT_FALSE(check_edges(g.mesh).closed());
  // Loaded as stated (mm): 0.101 × 0.122 × 0.031.
  const Vec3 ext = bounding_box(g.mesh.vertices).extents();
  EXPECT_NEAR(ext.x(), 0.101, 0.002);
  EXPECT_NEAR(ext.y(), 0.122, 0.002);
  // The part model refuses the open surface and names the bad edges.
  const std::string msg = input_error_of([&] { (void)load_part(file, LoadOptions{}); });
  EXPECT_NE(msg.find("open boundary edges"), std::string::npos) << msg;
}

// ---- sewing without the corpus -------------------------------------------------------

TEST(IgesSurfaces, ClosedSurfacesAreSewnIntoASolid) {
  test::TempDir tmp("ff-iges");
  const fs::path file = tmp / "housing_faces.iges";
  write_demo_part_iges_surfaces("housing", file);
  const RawGeometry g = read_iges(file, ReadOptions{});
  EXPECT_EQ(g.bodies, 1u);
  const Warning* w = find_warning(g.warnings, "sewn");
  ASSERT_NE(w, nullptr);
  EXPECT_NE(w->message.find("has only surfaces"), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("1 closed solid with 0 free edges"), std::string::npos) << w->message;
  EXPECT_EQ(w->message.find("stayed open"), std::string::npos) << w->message;
  const auto edges = check_edges(g.mesh);
  EXPECT_TRUE(edges.closed()) << edges.bad << " bad edges";
  const double v = mass_properties(g.mesh).volume;
  const double v_exact = demo_solid_info("housing").volume_mm3;
  EXPECT_NEAR(v, v_exact, 1e-3 * v_exact);  // outward after sewing: positive volume
}

TEST(IgesSurfaces, AMissingFaceLeavesTheShellOpenAndSaysSo) {
  test::TempDir tmp("ff-iges");
  const fs::path file = tmp / "plate_open.igs";
  write_demo_part_iges_surfaces("skew_plate", file, /*drop_top_face=*/true);
  const RawGeometry g = read_iges(file, ReadOptions{});
  const Warning* w = find_warning(g.warnings, "sewn");
  ASSERT_NE(w, nullptr);
  EXPECT_NE(w->message.find("open shell"), std::string::npos) << w->message;
  EXPECT_NE(w->message.find("stayed open"), std::string::npos) << w->message;
  EXPECT_EQ(w->message.find(" 0 free edges"), std::string::npos) << w->message;
  EXPECT_FALSE(g.mesh.empty());
  EXPECT_FALSE(check_edges(g.mesh).closed());
  const std::string msg = input_error_of([&] { (void)load_part(file, LoadOptions{}); });
  EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("open boundary edges"), std::string::npos) << msg;
}

// ---- refusals ------------------------------------------------------------------------

TEST(CadImportErrors, UnreadableFilesNameTheFile) {
  test::TempDir tmp("ff-bad");
  std::string noise;
  for (int i = 0; i < 4000; ++i) noise.push_back(static_cast<char>((i * 7919 + 13) % 251));
  test::write_text(tmp / "noise.step", noise);
  test::write_text(tmp / "text.step", "this is not a STEP file\n");
  test::write_text(tmp / "nodata.step", "ISO-10303-21;\nHEADER;\nENDSEC;\nDATA;\nENDSEC;\nEND-ISO-10303-21;\n");
  test::write_text(tmp / "empty.step", "");
  test::write_text(tmp / "noise.iges", noise);
  test::write_text(tmp / "text.igs", "this is not an IGES file\n");

  for (const char* name : {"noise.step", "text.step", "nodata.step"}) {
    const fs::path f = tmp / name;
    const std::string msg = input_error_of([&] { (void)read_step(f, ReadOptions{}); });
    EXPECT_NE(msg.find(f.string() + ": not a readable STEP file (reader status"), std::string::npos) << msg;
  }
  EXPECT_EQ(input_error_of([&] { (void)read_step(tmp / "empty.step", ReadOptions{}); }),
            (tmp / "empty.step").string() + ": the file is empty");
  EXPECT_EQ(input_error_of([&] { (void)read_step(tmp / "missing.step", ReadOptions{}); }),
            (tmp / "missing.step").string() + ": no such file");
  EXPECT_NE(input_error_of([&] { (void)read_step(tmp.path(), ReadOptions{}); }).find("is a directory"),
            std::string::npos);
  for (const char* name : {"noise.iges", "text.igs"}) {
    const fs::path f = tmp / name;
    const std::string msg = input_error_of([&] { (void)read_iges(f, ReadOptions{}); });
    EXPECT_EQ(msg.rfind(f.string() + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("IGES file"), std::string::npos) << msg;
  }
}

TEST(CadImportErrors, TruncatedStepIsRefused) {
  test::TempDir tmp("ff-trunc");
  (void)write_demo_parts(tmp.path(), DemoPartOptions{{"skew_plate"}, ReadOptions{}});
  const fs::path step = tmp / "skew_plate.step";
  const std::string bytes = read_file_bytes(step);
  const fs::path cut = tmp / "cut.step";
  test::write_text(cut, bytes.substr(0, bytes.size() / 2));
  const std::string msg = input_error_of([&] { (void)read_step(cut, ReadOptions{}); });
  EXPECT_EQ(msg.rfind(cut.string() + ": ", 0), 0u) << msg;
}

TEST(CadImportErrors, BadTessellationSettings) {
  test::TempDir tmp("ff-opt");
  (void)write_demo_parts(tmp.path(), DemoPartOptions{{"skew_plate"}, ReadOptions{}});
  const fs::path step = tmp / "skew_plate.step";
  ReadOptions o;
  o.chordal_deflection_mm = 0.0;
  EXPECT_NE(input_error_of([&] { (void)read_step(step, o); }).find("chordal_deflection_mm"), std::string::npos);
  o = ReadOptions{};
  o.angular_deflection_rad = std::nan("");
  EXPECT_NE(input_error_of([&] { (void)read_step(step, o); }).find("angular_deflection_rad"), std::string::npos);
}

// OCCT's transfer statistics must not reach stdout (command output is parseable JSON).
TEST(CadImport, PrintsNothing) {
  test::TempDir tmp("ff-quiet");
  (void)write_demo_parts(tmp.path(), DemoPartOptions{{"clip"}, ReadOptions{}});
  write_demo_part_iges_surfaces("clip", tmp / "clip.iges");
  ::testing::internal::CaptureStdout();
  const RawGeometry a = read_step(tmp / "clip.step", ReadOptions{});
  const RawGeometry b = read_iges(tmp / "clip.iges", ReadOptions{});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "");
  EXPECT_FALSE(a.mesh.empty());
  EXPECT_FALSE(b.mesh.empty());
}

// A finer deflection gives more triangles and a volume nearer the exact one.
TEST(CadImport, DeflectionControlsTheTessellation) {
  test::TempDir tmp("ff-defl");
  (void)write_demo_parts(tmp.path(), DemoPartOptions{{"rosette"}, ReadOptions{}});
  const fs::path step = tmp / "rosette.step";
  const double exact = demo_solid_info("rosette").volume_mm3;
  ReadOptions coarse;
  coarse.chordal_deflection_mm = 0.5;
  coarse.angular_deflection_rad = 0.5;
  const RawGeometry gc = read_step(step, coarse);
  const RawGeometry gf = read_step(step, ReadOptions{});
  EXPECT_LT(gc.mesh.triangles.size(), gf.mesh.triangles.size());
  EXPECT_TRUE(check_edges(gc.mesh).closed());
  EXPECT_TRUE(check_edges(gf.mesh).closed());
  const double ec = std::abs(mass_properties(gc.mesh).volume - exact);
  const double ef = std::abs(mass_properties(gf.mesh).volume - exact);
  EXPECT_LT(ef, ec);
  EXPECT_LT(ef, 1e-3 * exact);
}

// ---- parallel meshing ----------------------------------------------------------------

// OpenCASCADE meshes the faces in parallel (issue 16, ReadOptions::parallel_meshing): the mesh
// must be the serial mesher's, vertex for vertex and triangle for triangle, on 1 and 2 threads
// and on every load. `serial` is read with parallel_meshing off on one thread.
void expect_parallel_mesh_is_serial(const fs::path& file, std::size_t& triangles) {
  const bool iges = file.extension() == ".iges" || file.extension() == ".igs";
  auto read = [&](bool parallel, int threads) {
    ReadOptions o;
    o.parallel_meshing = parallel;
    tbb::task_arena arena(threads);
    return arena.execute([&] { return iges ? read_iges(file, o) : read_step(file, o); });
  };
  const RawGeometry serial = read(false, 1);
  ASSERT_GT(serial.mesh.triangles.size(), 100u) << file;
  triangles += serial.mesh.triangles.size();
  for (const int threads : {2, 1, 2}) {
    const RawGeometry g = read(true, threads);
    const std::string where = file.string() + ", " + std::to_string(threads) + " threads";
    ASSERT_EQ(g.mesh.vertices.size(), serial.mesh.vertices.size()) << where;
    ASSERT_EQ(g.mesh.triangles.size(), serial.mesh.triangles.size()) << where;
    for (std::size_t i = 0; i < serial.mesh.vertices.size(); ++i) {
      ASSERT_EQ(g.mesh.vertices[i], serial.mesh.vertices[i]) << where << ", vertex " << i;
    }
    for (std::size_t i = 0; i < serial.mesh.triangles.size(); ++i) {
      ASSERT_EQ(g.mesh.triangles[i], serial.mesh.triangles[i]) << where << ", triangle " << i;
    }
    EXPECT_EQ(g.bodies, serial.bodies) << where;
    EXPECT_EQ(g.warnings.size(), serial.warnings.size()) << where;
  }
}

TEST(CadMeshing, ParallelIsSerialOnTheDemoParts) {
  test::TempDir tmp("ff-parmesh");
  const std::vector<DemoPartFiles> parts = write_demo_parts(tmp.path(), DemoPartOptions{});
  ASSERT_EQ(parts.size(), 5u);
  std::size_t triangles = 0;
  for (const DemoPartFiles& f : parts) expect_parallel_mesh_is_serial(f.step, triangles);
  // The sewing path: the housing as trimmed surfaces only.
  write_demo_part_iges_surfaces("housing", tmp / "housing_faces.iges");
  expect_parallel_mesh_is_serial(tmp / "housing_faces.iges", triangles);
  EXPECT_GT(triangles, 10000u);
}

TEST(CadMeshing, ParallelIsSerialOnEveryCorpusStepAndIgesFile) {
  const auto dir = test::corpus_dir();
  if (!dir) GTEST_SKIP() << "../shared/data/objects is not present: the corpus's STEP and IGES files were not meshed";
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(*dir)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs")) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 7u) << "the corpus had 6 STEP files and 1 IGES file when this test was written";
  std::size_t triangles = 0;
  for (const fs::path& f : files) expect_parallel_mesh_is_serial(f, triangles);
  EXPECT_GT(triangles, 50000u);
}

}  // namespace
}  // namespace fingerforge
