// Units, orientation and framing (issue 2 items 6–8, SPEC §1).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/part.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

using test::box_mesh;

Part part_of(TriangleMesh m, const LoadOptions& opt = {}, bool units_in_mm = false) {
  RawGeometry raw;
  raw.mesh = std::move(m);
  raw.units_in_mm = units_in_mm;
  return make_part(std::move(raw), "p.stl", FileFormat::stl, opt);
}

const Warning* find_warning(const Part& p, const std::string& code) {
  for (const Warning& w : p.warnings) {
    if (w.code == code) return &w;
  }
  return nullptr;
}

TEST(PartUnits, ParseAndScale) {
  EXPECT_EQ(parse_unit("mm"), LengthUnit::mm);
  EXPECT_EQ(parse_unit("in"), LengthUnit::in);
  EXPECT_DOUBLE_EQ(mm_per_unit(LengthUnit::in), 25.4);
  try {
    (void)parse_unit("inch", "parts[0].units");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "parts[0].units: expected one of mm, cm, m, in; found 'inch'");
  }
  LoadOptions opt;
  opt.units = LengthUnit::cm;
  const Part p = part_of(box_mesh(1, 2, 3, Vec3(1, 1, 1)), opt);
  EXPECT_NEAR(p.mass.volume, 6000.0, 1e-9);
  EXPECT_LT((p.bbox_O.extents() - Vec3(10, 20, 30)).norm(), 1e-12);
  EXPECT_LT((p.com_file_mm - Vec3(15, 20, 25)).norm(), 1e-12);
  EXPECT_EQ(find_warning(p, "units"), nullptr);
}

TEST(PartUnits, ImplausiblySmallNamesTheLikelyUnit) {
  // A 100 × 80 × 30 mm part exported in metres and read as mm.
  const Part p = part_of(box_mesh(0.1, 0.08, 0.03));
  const Warning* w = find_warning(p, "units");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message, "p.stl: the part is 0.1 mm across; if the file is in metres, set units: m (it would be 100 mm)");
  // The example: 0.06 × 0.04 × 0.02.
  const Part q = part_of(box_mesh(0.06, 0.04, 0.02));
  ASSERT_NE(find_warning(q, "units"), nullptr);
  EXPECT_EQ(find_warning(q, "units")->message,
            "p.stl: the part is 0.06 mm across; if the file is in metres, set units: m (it would be 60 mm)");
}

// Issue 13: plausible parts are at least 1.5 mm across (1 mm before).
TEST(PartUnits, UnderOneAndAHalfMillimetresWarns) {
  const Part small = part_of(box_mesh(1.2, 1.0, 0.5));
  ASSERT_NE(find_warning(small, "units"), nullptr);
  EXPECT_EQ(find_warning(small, "units")->message,
            "p.stl: the part is 1.2 mm across; if the file is in inches, set units: in (it would be 30.48 mm)");
  EXPECT_EQ(find_warning(part_of(box_mesh(1.6, 1.0, 0.5)), "units"), nullptr);
  EXPECT_EQ(find_warning(part_of(box_mesh(1.5, 1.0, 0.5)), "units"), nullptr);
}

TEST(PartUnits, ImplausiblyLargeNamesTheLikelyUnit) {
  LoadOptions opt;
  opt.units = LengthUnit::m;
  const Part p = part_of(box_mesh(120, 40, 20), opt);  // 120 m across: it was mm
  const Warning* w = find_warning(p, "units");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message,
            "p.stl: the part is 120000 mm across; if the file is in millimetres, set units: mm (it would be 120 mm)");
}

// A file with units of its own (STEP, IGES, 3MF): the advice is the scale that undoes a
// mislabelled unit (bearing.iges declares mm and is in metres).
TEST(PartUnits, DeclaredUnitsThatLookWrongSuggestAScale) {
  const Part p = part_of(box_mesh(0.122, 0.101, 0.031), {}, /*units_in_mm=*/true);
  const Warning* w = find_warning(p, "units");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message, "p.stl: the part is 0.122 mm across in the units the file declares; if the file's declared "
                        "unit is wrong, set scale: 1000 (it would be 122 mm)");
}

TEST(PartUnits, NoUnitFitsSaysSo) {
  const Part p = part_of(box_mesh(1e-5, 1e-5, 1e-5));
  const Warning* w = find_warning(p, "units");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message, "p.stl: the part is 1e-05 mm across, implausibly small in any unit (parts are 1.5 mm to 5 m "
                        "across): check the file, its units and its scale");
}

// scale (issue 13): a plain factor after the units, before up/rotation, on the vertices and
// on a given com alike.
TEST(PartScale, MultipliesEveryLengthAfterTheUnits) {
  LoadOptions opt;
  opt.units = LengthUnit::cm;
  opt.scale = 4;
  const Part p = part_of(box_mesh(1, 0.5, 0.25, Vec3(1, 1, 1)), opt);  // 1 × 0.5 × 0.25 cm, times 4
  EXPECT_EQ(p.scale, 4.0);
  EXPECT_EQ(p.mm_per_file_unit, 10.0);
  EXPECT_LT((p.bbox_O.extents() - Vec3(40, 20, 10)).norm(), 1e-12);
  EXPECT_NEAR(p.mass.volume, 8000.0, 1e-9);
  EXPECT_LT((p.com_file_mm - Vec3(60, 50, 45)).norm(), 1e-12);
  EXPECT_EQ(find_warning(p, "units"), nullptr);
  // A given com is in file units and is scaled with the vertices.
  opt.com_file = Vec3(1.5, 1.25, 1.125);
  opt.up = UpAxis::pos_x;
  const Part q = part_of(box_mesh(1, 0.5, 0.25, Vec3(1, 1, 1)), opt);
  EXPECT_LT((q.com_file_mm - Vec3(60, 50, 45)).norm(), 1e-12);
  EXPECT_LT((q.bbox_O.extents() - Vec3(10, 20, 40)).norm(), 1e-12);  // up +x after the scale
  // A normalised mesh scaled to size loads without a units warning; unscaled it warns.
  EXPECT_NE(find_warning(part_of(box_mesh(1, 0.5, 0.25)), "units"), nullptr);
  LoadOptions norm;
  norm.scale = 64;
  EXPECT_EQ(find_warning(part_of(box_mesh(1, 0.5, 0.25), norm), "units"), nullptr);
}

TEST(PartScale, MustBeAFiniteFactorAboveZero) {
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    LoadOptions opt;
    opt.scale = bad;
    try {
      (void)part_of(box_mesh(1, 1, 1), opt);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("p.stl: scale: expected a finite factor > 0, found ", 0), 0u) << e.what();
    }
  }
}

// The hint for a grasp_space.depth error (search.cpp calls it): the unit that would make
// the part taller than the contact plane is deep, or nothing.
TEST(PartUnits, LikelyUnitHintForAPartLessTallThanNeeded) {
  const Part p = part_of(box_mesh(0.06, 0.04, 0.015));
  EXPECT_EQ(likely_unit_hint(p, 5), "if the file is in metres, set units: m (the part would be 15 mm tall)");
  EXPECT_EQ(likely_unit_hint(p, 20), "");  // 15 mm in metres is still too short
  const Part declared = part_of(box_mesh(0.06, 0.04, 0.015), {}, /*units_in_mm=*/true);
  EXPECT_EQ(likely_unit_hint(declared, 5),
            "if the file's declared unit is wrong, set scale: 1000 (the part would be 15 mm tall)");
  LoadOptions in_m;
  in_m.units = LengthUnit::m;
  EXPECT_EQ(likely_unit_hint(part_of(box_mesh(0.06, 0.04, 0.015), in_m), 5), "");  // metres already: it is 15 mm
}

TEST(PartMessages, CountsInCorrectEnglish) {
  TriangleMesh m = box_mesh(30, 20, 10);
  m.triangles.push_back({0, 0, 1});  // one repeated-vertex face
  const Part p = part_of(m);
  const Warning* w = find_warning(p, "degenerate_faces");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->message, "dropped 1 degenerate face (repeated vertex or zero area)");
  // A file of one zero-area face: "its 1 face is degenerate", not "all 1 faces are".
  TriangleMesh one;
  one.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  one.triangles = {{0, 1, 2}};
  try {
    (void)part_of(one);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "p.stl: no usable triangles: its 1 face is degenerate (zero area)");
  }
}

TEST(PartUnits, FileUnitsWinOverTheCallersAndSaySo) {
  LoadOptions opt;
  opt.units = LengthUnit::in;
  opt.units_given = true;
  const Part p = part_of(box_mesh(10, 10, 10), opt, /*units_in_mm=*/true);
  EXPECT_NEAR(p.mass.volume, 1000.0, 1e-9);
  EXPECT_NE(find_warning(p, "units_ignored"), nullptr);
}

TEST(PartOrientation, UpRotationsAreTheSpecsFixedRotations) {
  const Vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_EQ(up_rotation(UpAxis::pos_x) * x, z);
  EXPECT_EQ(up_rotation(UpAxis::neg_x) * -x, z);
  EXPECT_EQ(up_rotation(UpAxis::pos_y) * y, z);
  EXPECT_EQ(up_rotation(UpAxis::neg_y) * -y, z);
  EXPECT_EQ(up_rotation(UpAxis::neg_z) * -z, z);
  // SPEC §1 names the rotations: +x is Ry(−90°), so z goes to −x; +y is Rx(+90°), z → −y.
  EXPECT_EQ(up_rotation(UpAxis::pos_x) * z, -x);
  EXPECT_EQ(up_rotation(UpAxis::pos_y) * z, -y);
  EXPECT_EQ(up_rotation(UpAxis::neg_z) * y, -y);  // Rx(180°)
  for (UpAxis a : {UpAxis::pos_x, UpAxis::neg_x, UpAxis::pos_y, UpAxis::neg_y, UpAxis::pos_z, UpAxis::neg_z}) {
    EXPECT_NEAR(up_rotation(a).determinant(), 1.0, 0.0);
    EXPECT_EQ(parse_up_axis(up_axis_name(a)), a);
  }
}

TEST(PartOrientation, RotateDegIsExtrinsicXThenYThenZ) {
  const Mat3 r = rotation_from_degrees(Vec3(90, 0, 90));
  // Rx(90) takes y to z; then Rz(90) leaves z: y → z. x: Rx leaves it, Rz(90) takes it to y.
  EXPECT_LT((r * Vec3(0, 1, 0) - Vec3(0, 0, 1)).norm(), 1e-15);
  EXPECT_LT((r * Vec3(1, 0, 0) - Vec3(0, 1, 0)).norm(), 1e-15);
  const Mat3 g = rotation_from_degrees(Vec3(10, 20, 30));
  const double d = M_PI / 180;
  const Mat3 expected = (Eigen::AngleAxisd(30 * d, Vec3::UnitZ()) * Eigen::AngleAxisd(20 * d, Vec3::UnitY()) *
                         Eigen::AngleAxisd(10 * d, Vec3::UnitX()))
                            .toRotationMatrix();
  EXPECT_LT((g - expected).norm(), 1e-15);
}

TEST(PartOrientation, UpThenRotateFramesThePart) {
  // A 40 (x) × 20 (y) × 10 (z) box lying along x; up +x stands it on end.
  LoadOptions opt;
  opt.up = UpAxis::pos_x;
  const Part p = part_of(box_mesh(40, 20, 10, Vec3(5, 0, 0)), opt);
  EXPECT_LT((p.bbox_O.extents() - Vec3(10, 20, 40)).norm(), 1e-12);
  EXPECT_NEAR(p.z_top, 20.0, 1e-12);
  // The COM is reported in the file's axes, before the rotation.
  EXPECT_LT((p.com_file_mm - Vec3(25, 10, 5)).norm(), 1e-12);
  opt.rotate_deg = Vec3(0, 0, 90);
  const Part q = part_of(box_mesh(40, 20, 10, Vec3(5, 0, 0)), opt);
  EXPECT_LT((q.bbox_O.extents() - Vec3(20, 10, 40)).norm(), 1e-12);
  EXPECT_LT((q.com_file_mm - Vec3(25, 10, 5)).norm(), 1e-12);
}

TEST(PartFrame, OriginAtTheComAndZTop) {
  const Part p = part_of(test::prism_mesh(6, 10, 8, 2));
  EXPECT_LT(p.mass.com.norm(), 1e-15);
  EXPECT_NEAR(p.z_top, 4.0, 1e-12);
  EXPECT_NEAR(p.bbox_O.min.z(), -4.0, 1e-12);
  EXPECT_LT((p.com_file_mm - Vec3(0, 0, 6)).norm(), 1e-12);
  // The mesh in O has its volume centre at the origin.
  EXPECT_LT(mass_properties(p.mesh_O).com.norm(), 1e-12);
}

TEST(PartFrame, GivenComIsTransformedWithTheMesh) {
  LoadOptions opt;
  opt.units = LengthUnit::cm;
  opt.up = UpAxis::neg_z;
  opt.com_file = Vec3(0.5, 0.5, 0.2);  // cm, file frame
  const Part p = part_of(box_mesh(1, 1, 1), opt);
  EXPECT_LT((p.com_file_mm - Vec3(5, 5, 2)).norm(), 1e-12);
  // After Rx(180°) the file's z = 2 mm (of 0..10) is 2 mm below the new top.
  EXPECT_NEAR(p.z_top, 2.0, 1e-12);
  // Inertia about the given COM: parallel-axis shift by 3 mm along z from the centre.
  const double v = 1000.0;
  EXPECT_NEAR(p.mass.inertia_per_density(0, 0), v / 12 * 200 + v * 9, 1e-6);
}

}  // namespace
}  // namespace fingerforge
