// Validation and repair (issue 2 item 9): each invalid input gives its own finding.
#include <gtest/gtest.h>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/part/part.hpp"
#include "fingerforge/part/validation.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

using test::box_mesh;

// Every triangle with its own three vertices, as STL stores them.
TriangleMesh soup(const TriangleMesh& m) {
  TriangleMesh s;
  for (const Triangle& t : m.triangles) {
    const auto base = static_cast<std::uint32_t>(s.vertices.size());
    for (int k = 0; k < 3; ++k) s.vertices.push_back(m.vertices[t[k]]);
    s.triangles.push_back({base, base + 1, base + 2});
  }
  return s;
}

ValidationReport clean(TriangleMesh& m) {
  Warnings w;
  return clean_mesh(m, CleanOptions{}, w);
}

bool has_warning(const Warnings& ws, const std::string& code) {
  for (const Warning& w : ws) {
    if (w.code == code) return true;
  }
  return false;
}

Part part_of(TriangleMesh m, const LoadOptions& opt = {}) {
  RawGeometry raw;
  raw.mesh = std::move(m);
  return make_part(std::move(raw), "test.stl", FileFormat::stl, opt);
}

std::string load_error(TriangleMesh m, const LoadOptions& opt = {}) {
  try {
    (void)part_of(std::move(m), opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Validation, WeldsTriangleSoupIntoClosedBox) {
  TriangleMesh m = soup(box_mesh(3, 4, 5));
  ASSERT_EQ(m.vertices.size(), 36u);
  const ValidationReport r = clean(m);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(r.merged_vertices, 28u);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.inconsistent_edges, 0u);
  EXPECT_EQ(r.shells, 1u);
  EXPECT_TRUE(r.volume_trustworthy());
  EXPECT_FALSE(r.inverted_fixed);
}

TEST(Validation, FixesAllInvertedFaces) {
  TriangleMesh m = test::inverted(box_mesh(3, 4, 5));
  Warnings w;
  const ValidationReport r = clean_mesh(m, {}, w);
  EXPECT_TRUE(r.inverted_fixed);
  EXPECT_TRUE(has_warning(w, "inverted"));
  EXPECT_NEAR(mass_properties(m).volume, 60.0, 1e-12);
  const Part p = part_of(test::inverted(box_mesh(3, 4, 5)));
  EXPECT_NEAR(p.mass.volume, 60.0, 1e-12);
}

TEST(Validation, OpenMeshIsAnErrorNamingTheEdgesAndTheRemedy) {
  TriangleMesh m = box_mesh(3, 4, 5);
  m.triangles.pop_back();
  TriangleMesh copy = m;
  const ValidationReport r = clean(copy);
  EXPECT_EQ(r.boundary_edges, 3u);
  EXPECT_FALSE(r.volume_trustworthy());
  const std::string err = load_error(m);
  EXPECT_NE(err.find("test.stl"), std::string::npos) << err;
  EXPECT_NE(err.find("3 open boundary edges"), std::string::npos) << err;
  EXPECT_NE(err.find("repair the file"), std::string::npos) << err;
  EXPECT_NE(err.find("com"), std::string::npos) << err;
}

TEST(Validation, OpenMeshLoadsWithAGivenComAndAWarning) {
  TriangleMesh m = box_mesh(3, 4, 5);
  m.triangles.pop_back();
  LoadOptions opt;
  opt.com_file = Vec3(1.5, 2, 2.5);
  const Part p = part_of(m, opt);
  EXPECT_TRUE(p.com_given);
  EXPECT_TRUE(has_warning(p.warnings, "open_mesh"));
  EXPECT_NEAR(p.z_top, 2.5, 1e-12);
  EXPECT_LT((p.com_file_mm - Vec3(1.5, 2, 2.5)).norm(), 1e-12);
}

TEST(Validation, InconsistentWindingIsAnError) {
  TriangleMesh m = box_mesh(3, 4, 5);
  std::swap(m.triangles[5][1], m.triangles[5][2]);
  TriangleMesh copy = m;
  const ValidationReport r = clean(copy);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.inconsistent_edges, 3u);
  const std::string err = load_error(m);
  EXPECT_NE(err.find("3 inconsistently wound edges"), std::string::npos) << err;
}

TEST(Validation, DropsDuplicateFacesAndKeepsTheVolume) {
  TriangleMesh m = box_mesh(3, 4, 5);
  m.triangles.push_back(m.triangles[2]);                                    // same winding
  m.triangles.push_back({m.triangles[4][1], m.triangles[4][2], m.triangles[4][0]});  // rotated copy
  Warnings w;
  const ValidationReport r = clean_mesh(m, {}, w);
  EXPECT_EQ(r.duplicate_faces, 2u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(r.volume_trustworthy());
  EXPECT_TRUE(has_warning(w, "duplicate_faces"));
  EXPECT_NEAR(mass_properties(m).volume, 60.0, 1e-12);
}

TEST(Validation, OppositeDuplicatePairCancels) {
  TriangleMesh m = box_mesh(3, 4, 5);
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({1, 1, 1});
  m.vertices.push_back({2, 1, 1});
  m.vertices.push_back({1, 2, 1});
  m.triangles.push_back({base, base + 1, base + 2});
  m.triangles.push_back({base, base + 2, base + 1});
  const ValidationReport r = clean(m);
  EXPECT_EQ(r.duplicate_faces, 2u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);  // the wall's vertices are no longer referenced
  EXPECT_TRUE(r.volume_trustworthy());
}

TEST(Validation, DropsDegenerateFaces) {
  TriangleMesh m = box_mesh(3, 4, 5);
  m.triangles.push_back({0, 0, 1});  // repeated vertex
  // A zero-area sliver (three distinct collinear vertices).
  const auto base = static_cast<std::uint32_t>(m.vertices.size());
  m.vertices.push_back({0, 0, 2});
  m.vertices.push_back({0, 0, 3});
  m.vertices.push_back({0, 0, 4});
  m.triangles.push_back({base, base + 1, base + 2});
  Warnings w;
  const ValidationReport r = clean_mesh(m, {}, w);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(has_warning(w, "degenerate_faces"));
}

TEST(Validation, OnlyZeroAreaFacesIsAnError) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  m.triangles = {{0, 1, 2}, {1, 2, 3}, {0, 0, 3}};
  const std::string err = load_error(m);
  EXPECT_NE(err.find("no usable triangles"), std::string::npos) << err;
  EXPECT_NE(err.find("all 3 faces"), std::string::npos) << err;
}

TEST(Validation, NonManifoldEdgeLoadsWithAWarning) {
  // Two boxes sharing one edge: closed and oriented, but the edge has four faces.
  const TriangleMesh a = test::merged(box_mesh(1, 1, 1), box_mesh(1, 1, 1, Vec3(1, 1, 0)));
  const Part p = part_of(a);
  EXPECT_EQ(p.validation.nonmanifold_edges, 1u);
  EXPECT_EQ(p.validation.shells, 1u);
  EXPECT_TRUE(has_warning(p.warnings, "nonmanifold_edges"));
  EXPECT_NEAR(p.mass.volume, 2.0, 1e-12);
  EXPECT_LT((p.com_file_mm - Vec3(1, 1, 0.5)).norm(), 1e-12);
}

TEST(Validation, TwoSeparateShellsAreOnePart) {
  const TriangleMesh a = test::merged(box_mesh(1, 1, 1), box_mesh(2, 2, 2, Vec3(5, 0, 0)));
  const Part p = part_of(a);
  EXPECT_EQ(p.validation.shells, 2u);
  EXPECT_NEAR(p.mass.volume, 9.0, 1e-12);
  EXPECT_NEAR(p.com_file_mm.x(), (0.5 * 1 + 6 * 8) / 9.0, 1e-12);
}

TEST(Validation, NonFiniteCoordinateIsAnError) {
  TriangleMesh m = box_mesh(1, 1, 1);
  m.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string err = load_error(m);
  EXPECT_NE(err.find("vertex 3 has a coordinate that is not finite"), std::string::npos) << err;
}

TEST(Validation, EmptyMeshIsAnError) {
  EXPECT_NE(load_error(TriangleMesh{}).find("no triangles"), std::string::npos);
}

TEST(Validation, PointCloudNeedsACom) {
  RawGeometry raw;
  raw.is_point_cloud = true;
  raw.cloud.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  raw.cloud.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  try {
    (void)make_part(raw, "scan.ply", FileFormat::ply, {});
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scan.ply: a point cloud has no volume"), std::string::npos) << e.what();
  }
  LoadOptions opt;
  opt.com_file = Vec3(0.5, 0.5, 0);
  const Part p = make_part(raw, "scan.ply", FileFormat::ply, opt);
  EXPECT_TRUE(p.is_point_cloud);
  EXPECT_LT((p.cloud_O.points[1] - Vec3(0.5, -0.5, 0)).norm(), 1e-12);
}

}  // namespace
}  // namespace fingerforge
