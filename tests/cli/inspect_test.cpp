// fingerforge inspect end to end: JSON fields, options, and errors with a non-zero exit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

using nlohmann::json;
using test::run_fingerforge;

class InspectCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // 40 × 20 × 10 mm box whose COM is at (25, 10, 5) in the file.
    write_stl_binary(test::box_mesh(40, 20, 10, Vec3(5, 0, 0)), dir_ / "box.stl");
  }
  std::string file(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  test::TempDir dir_{"ff-inspect"};
};

TEST_F(InspectCli, JsonHasTheIssueFields) {
  const auto r = run_fingerforge("inspect " + file("box.stl") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["volume"].get<double>(), 8000.0, 1e-6);
  EXPECT_NEAR(j["com"][0].get<double>(), 25.0, 1e-6);
  EXPECT_NEAR(j["com"][1].get<double>(), 10.0, 1e-6);
  EXPECT_NEAR(j["com"][2].get<double>(), 5.0, 1e-6);
  EXPECT_NEAR(j["z_top"].get<double>(), 5.0, 1e-6);
  EXPECT_NEAR(j["bbox"]["min"][0].get<double>(), -20.0, 1e-6);
  EXPECT_NEAR(j["bbox"]["extents"][1].get<double>(), 20.0, 1e-6);
  EXPECT_EQ(j["triangles"].get<int>(), 12);
  EXPECT_EQ(j["validation"]["input_triangles"].get<int>(), 12);
  EXPECT_EQ(j["validation"]["merged_vertices"].get<int>(), 28);
  EXPECT_EQ(j["validation"]["boundary_edges"].get<int>(), 0);
  EXPECT_EQ(j["validation"]["degenerate_faces"].get<int>(), 0);
  EXPECT_TRUE(j["warnings"].empty());
}

TEST_F(InspectCli, UnitsUpAndRotation) {
  const auto r = run_fingerforge("inspect " + file("box.stl") + " --units cm --up +x --rotate-deg 0,0,90 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["volume"].get<double>(), 8e6, 1e-3);
  EXPECT_NEAR(j["com"][0].get<double>(), 250.0, 1e-6);  // file axes, mm
  // up +x stands the 400 mm length on end; Rz(90°) swaps the horizontal extents.
  EXPECT_NEAR(j["bbox"]["extents"][0].get<double>(), 200.0, 1e-6);
  EXPECT_NEAR(j["bbox"]["extents"][1].get<double>(), 100.0, 1e-6);
  EXPECT_NEAR(j["z_top"].get<double>(), 200.0, 1e-6);
}

TEST_F(InspectCli, TextOutputNamesTheNumbers) {
  const auto r = run_fingerforge("inspect " + file("box.stl") + " --density 1.24");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("volume      8000 mm³"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mass        9.92 g"), std::string::npos) << r.out;
}

TEST_F(InspectCli, MissingFileIsAnErrorWithExit2) {
  const auto r = run_fingerforge("inspect " + file("nope.stl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.signal, 0);
  EXPECT_NE(r.err.find("nope.stl: no such file"), std::string::npos) << r.err;
}

TEST_F(InspectCli, DirectoryIsAnError) {
  std::filesystem::create_directory(dir_ / "d.stl");
  const auto r = run_fingerforge("inspect " + file("d.stl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
}

TEST_F(InspectCli, OpenMeshIsRefusedAndAcceptedWithCom) {
  TriangleMesh m = test::box_mesh(10, 10, 10);
  m.triangles.pop_back();
  write_stl_binary(m, dir_ / "open.stl");
  const auto r = run_fingerforge("inspect " + file("open.stl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("3 open boundary edges"), std::string::npos) << r.err;
  const auto ok = run_fingerforge("inspect " + file("open.stl") + " --com 5,5,5 --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(json::parse(ok.out)["warnings"][0]["code"], "open_mesh");
}

TEST_F(InspectCli, BadOptionValuesAreErrors) {
  auto r = run_fingerforge("inspect " + file("box.stl") + " --units furlong");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--units: expected one of mm, cm, m, in; found 'furlong'"), std::string::npos) << r.err;
  r = run_fingerforge("inspect " + file("box.stl") + " --up z+");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--up: expected one of"), std::string::npos) << r.err;
}

TEST_F(InspectCli, UnknownExtensionIsAnError) {
  test::write_text(dir_ / "part.dwg", "x");
  const auto r = run_fingerforge("inspect " + file("part.dwg"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown file type '.dwg'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace fingerforge
