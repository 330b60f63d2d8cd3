// The printable fingers (issue 6 item 4): valid solids; watertight, consistently oriented
// STL; d_f and h_t measured on the exported mesh; STEP re-import volume; byte-identical
// files; errors naming the value and the limit; `fingerforge finger`.
#include "fingerforge/cad/finger.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "fingerforge/part/mass_properties.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/part/validation.hpp"
#include "support/files_once.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

FingerDesign design(double d_f, double h_t = 3.0, FingerMount mount = FingerMount::franka) {
  FingerDesign d;
  d.shape.tip_depth = h_t;
  d.shape.mount = mount;
  d.shape = with_three_contacts(d.shape, d_f);
  return d;
}

// The message of the InputError that validate() throws, or "" when it does not.
std::string error_of(const FingerDesign& d) {
  try {
    d.validate("finger");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The design values of the paper's two results (Fig. 21: d_f = 33 for object set 1, 11
// for object set 2), on both mounts, and a tip shallower than its radius.
struct Case {
  double d_f;
  double h_t;
  FingerMount mount;
  double tip_radius = 1.0;
  double base_width = 6.0;
};
const Case kCases[] = {
    {33, 3, FingerMount::franka},
    {11, 3, FingerMount::franka},
    {33, 3, FingerMount::flat},
    {11, 3, FingerMount::flat},
    {5, 3, FingerMount::franka},
    {20, 0.8, FingerMount::franka, 1.5},
    {15, 0.5, FingerMount::franka, 2.0, 2.0},
};

FingerDesign design_of(const Case& c) {
  FingerDesign d = design(c.d_f, c.h_t, c.mount);
  d.shape.tip_radius = c.tip_radius;
  d.shape.base_width = c.base_width;
  return d;
}

std::string name_of(const Case& c) {
  std::ostringstream s;
  s << "d_f=" << c.d_f << " h_t=" << c.h_t << " " << mount_name(c.mount) << " r=" << c.tip_radius
    << " base_width=" << c.base_width;
  return s.str();
}

// Every case, written once for the suite: the tests below read from here.
class FingerFilesTest : public test::FilesOnceTest<FingerFilesTest, std::vector<FingerFiles>> {
 public:
  static constexpr const char* kTag = "ff-finger";
  static std::vector<FingerFiles> write(const fs::path& dir) {
    std::vector<FingerFiles> files;
    for (std::size_t i = 0; i < std::size(kCases); ++i) {
      files.push_back(write_fingers(design_of(kCases[i]), dir / ("case" + std::to_string(i))));
    }
    return files;
  }
};

TEST(FingerSolid, EachSolidPassesBRepCheck) {
  for (const Case& c : kCases) {
    for (int finger = 1; finger <= kFingerCount; ++finger) {
      SCOPED_TRACE(name_of(c) + " finger " + std::to_string(finger));
      const FingerSolidInfo s = finger_solid_info(design_of(c), finger);
      EXPECT_TRUE(s.valid);
      EXPECT_EQ(s.solids, 1u);
      EXPECT_GT(s.volume_mm3, 0.0);
      // The tips' apex is the front of the finger, on x_F = 0.
      EXPECT_NEAR(s.bbox_mm.max.x(), 0.0, 1e-6);
      EXPECT_NEAR(s.bbox_mm.min.z(), -design_of(c).shape.tip_height / 2, 1e-6);
      EXPECT_NEAR(s.bbox_mm.max.z(), design_of(c).shape.datum_height(), 1e-6);
    }
  }
}

TEST(FingerSolid, TwoTipsAddTheSecondTipsVolume) {
  // A tip of the default shape (h_t 3 > r 1): a 2r × (h_t − r) stem and a half disc, 4 mm tall.
  const double r = 1.0, h_t = 3.0, height = 4.0;
  const double tip = (2 * r * (h_t - r) + std::acos(-1.0) * r * r / 2) * height;
  const double v1 = finger_solid_info(design(33, h_t), 1).volume_mm3;
  const double v2 = finger_solid_info(design(33, h_t), 2).volume_mm3;
  EXPECT_NEAR(v2 - v1, tip, 1e-6 * v1);
}

TEST_F(FingerFilesTest, StlIsWatertightAndConsistentlyOriented) {
  for (std::size_t i = 0; i < files_->size(); ++i) {
    for (const FingerFile& f : (*files_)[i].fingers) {
      SCOPED_TRACE(name_of(kCases[i]) + " finger " + std::to_string(f.finger));
      RawGeometry g = parse_stl(test::read_text(f.stl), f.stl.string());
      Warnings w;
      const ValidationReport rep = clean_mesh(g.mesh, CleanOptions{}, w);
      EXPECT_EQ(rep.boundary_edges, 0u);
      EXPECT_EQ(rep.inconsistent_edges, 0u);
      EXPECT_EQ(rep.nonmanifold_edges, 0u);
      EXPECT_TRUE(rep.volume_trustworthy());
      EXPECT_FALSE(rep.inverted_fixed);
      EXPECT_EQ(rep.shells, 1u);
      EXPECT_GT(mass_properties(g.mesh).volume, 0.0);
      // The 3MF holds the same mesh.
      const RawGeometry m3 = read_3mf(f.threemf);
      EXPECT_EQ(m3.mesh.triangles.size(), f.triangles);
    }
  }
}

// Measured on the exported mesh: d_f within 0.01 mm and h_t within 0.01 mm.
TEST_F(FingerFilesTest, TipDistanceAndDepthMeasuredOnTheMesh) {
  for (std::size_t i = 0; i < files_->size(); ++i) {
    const Case& c = kCases[i];
    for (const FingerFile& f : (*files_)[i].fingers) {
      SCOPED_TRACE(name_of(c) + " finger " + std::to_string(f.finger));
      const RawGeometry g = parse_stl(test::read_text(f.stl), f.stl.string());
      const FingerMeasurement m = measure_finger_mesh(g.mesh);
      ASSERT_EQ(m.tip_offsets_mm.size(), static_cast<std::size_t>(f.finger));
      if (f.finger == 1) {
        EXPECT_NEAR(m.tip_offsets_mm[0], 0.0, 0.01);
      } else {
        EXPECT_NEAR(m.tip_distance_mm, c.d_f, 0.01);
        EXPECT_NEAR(m.tip_offsets_mm[0], -c.d_f / 2, 0.01);
        EXPECT_NEAR(m.tip_offsets_mm[1], c.d_f / 2, 0.01);
      }
      EXPECT_NEAR(m.tip_depth_mm, c.h_t, 0.01);
      EXPECT_NEAR(m.apex_x_mm, 0.0, 0.01);
      EXPECT_NEAR(m.contact_plane_z_mm, 0.0, 0.01);  // the contact points lie on the contact plane
      EXPECT_NEAR(m.tip_height_mm, 4.0, 0.01);
      // What write_fingers reported is the same measurement (it measures the mesh in double,
      // the STL holds it in float).
      ASSERT_EQ(f.measured.tip_offsets_mm.size(), m.tip_offsets_mm.size());
      for (std::size_t k = 0; k < m.tip_offsets_mm.size(); ++k) {
        EXPECT_NEAR(f.measured.tip_offsets_mm[k], m.tip_offsets_mm[k], 1e-5);
      }
    }
  }
}

TEST_F(FingerFilesTest, StepReimportsToTheSameVolume) {
  for (std::size_t i = 0; i < files_->size(); ++i) {
    for (const FingerFile& f : (*files_)[i].fingers) {
      SCOPED_TRACE(name_of(kCases[i]) + " finger " + std::to_string(f.finger));
      const RawGeometry g = read_step(f.step, ReadOptions{});
      EXPECT_EQ(g.bodies, 1u);
      const double v = mass_properties(g.mesh).volume;
      EXPECT_NEAR(v, f.solid.volume_mm3, 1e-3 * f.solid.volume_mm3);
      EXPECT_NEAR(f.mesh_volume_mm3, v, 1e-9 * v);
    }
  }
}

TEST_F(FingerFilesTest, ManifestAndPreview) {
  const FingerFiles& files = (*files_)[0];
  ASSERT_TRUE(fs::exists(files.preview));
  const std::string png = test::read_text(files.preview);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const auto j = nlohmann::json::parse(test::read_text(files.manifest));
  EXPECT_EQ(j["design"]["d_f_mm"], 33.0);
  EXPECT_EQ(j["design"]["mount"], "franka");
  EXPECT_EQ(j["design"]["datum_height_mm"], 45.0);
  ASSERT_EQ(j["fingers"].size(), 2u);
  EXPECT_EQ(j["fingers"][1]["step"], "finger2.step");
  EXPECT_NEAR(j["fingers"][1]["measured_on_mesh"]["tip_distance_mm"].get<double>(), 33.0, 0.01);
  for (const char* n : {"finger1.step", "finger1.stl", "finger1.3mf", "finger2.step", "finger2.stl", "finger2.3mf"}) {
    EXPECT_TRUE(fs::exists(files.dir / n)) << n;
  }
}

// Finger 1 does not depend on d_f, nor does finger 2's volume (its two tips only move along
// the plate), and finger 2 has one tip more than finger 1: for r = 1, h_t = 3 a half disc of
// radius 1 on a 2 × 2 stem, (π/2 + 4) mm² over the 4 mm tip height.
TEST_F(FingerFilesTest, VolumesDifferByOneTip) {
  const FingerFiles& d33 = (*files_)[0];
  const FingerFiles& d11 = (*files_)[1];
  const double tip = (M_PI / 2 + 4.0) * 4.0;
  EXPECT_NEAR(d33.fingers[0].solid.volume_mm3, d11.fingers[0].solid.volume_mm3, 1e-6);
  EXPECT_NEAR(d33.fingers[1].solid.volume_mm3, d11.fingers[1].solid.volume_mm3, 1e-6);
  for (const FingerFiles* f : {&d33, &d11}) {
    EXPECT_NEAR(f->fingers[1].solid.volume_mm3 - f->fingers[0].solid.volume_mm3, tip, 1e-6);
    EXPECT_NEAR(f->fingers[1].measured.tip_distance_mm, f == &d33 ? 33.0 : 11.0, 0.01);
  }
}

// The solid is built from the shape's tip list: three tips on finger 2 at +10, 0 and −12 mm
// along y_g stand at y_F = −10, 0 and +12 (finger 2's frame turns y), and add two tips' volume.
TEST(FingerSolid, TipsComeFromTheShapesList) {
  FingerDesign d = design(33);
  d.shape.tips[1] = {Tip{10.0, 3.0}, Tip{0.0, 3.0}, Tip{-12.0, 3.0}};
  test::TempDir dir("ff-finger-tips");
  FingerWriteOptions opt;
  opt.preview = false;
  const FingerFiles files = write_fingers(d, dir.path(), opt);
  const FingerMeasurement& m = files.fingers[1].measured;
  ASSERT_EQ(m.tip_offsets_mm.size(), 3u);
  EXPECT_NEAR(m.tip_offsets_mm[0], -10.0, 0.01);
  EXPECT_NEAR(m.tip_offsets_mm[1], 0.0, 0.01);
  EXPECT_NEAR(m.tip_offsets_mm[2], 12.0, 0.01);
  EXPECT_NEAR(m.tip_depth_mm, 3.0, 0.01);
  const double tip = (M_PI / 2 + 4.0) * 4.0;
  EXPECT_NEAR(files.fingers[1].solid.volume_mm3 - files.fingers[0].solid.volume_mm3, 2 * tip, 1e-6);
  // A tip off the base is refused, naming it.
  d.shape.tips[1].push_back(Tip{21.5, 3.0});
  EXPECT_NE(error_of(d).find("finger 2's tip at -21.5 mm does not fit"), std::string::npos) << error_of(d);
}

// A design beyond d_f (issue 17 §1): a 2 + 2 finger with its pair off centre prints with finger
// 1's tips where design_tips() puts them (y_F = y_g on finger 1), measured on the mesh, and the
// manifest names its contacts.
TEST(FingerFiles, ATwoPlusTwoFingerOffCentrePrintsItsDesign) {
  Design dd;
  dd.d_f = 21;
  dd.tips_1 = 2;
  dd.d_1 = 12;
  dd.offset = 4;
  dd.tip_depth = 2.5;
  FingerDesign d;
  d.shape = finger_shape(FingerSettings{}, dd);
  test::TempDir dir("ff-finger-22");
  const FingerFiles files = write_fingers(d, dir.path());
  const FingerMeasurement& m = files.fingers[0].measured;
  ASSERT_EQ(m.tip_offsets_mm.size(), 2u);
  EXPECT_NEAR(m.tip_offsets_mm[0], 4.0 - 6.0, 0.01);
  EXPECT_NEAR(m.tip_offsets_mm[1], 4.0 + 6.0, 0.01);
  EXPECT_NEAR(m.tip_distance_mm, 12.0, 0.01);
  EXPECT_NEAR(m.tip_depth_mm, 2.5, 0.01);
  EXPECT_NEAR(files.fingers[1].measured.tip_distance_mm, 21.0, 0.01);
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "fingers.json"));
  EXPECT_EQ(j.at("fingers").at(0).at("tips"), "CP1a, CP1b");
  EXPECT_EQ(j.at("fingers").at(1).at("tips"), "CP2, CP3");
  EXPECT_TRUE(fs::exists(dir.path() / "preview.png"));
}

TEST(FingerFiles, SameDesignSameBytes) {
  test::TempDir a("ff-finger-a"), b("ff-finger-b");
  FingerWriteOptions opt;
  opt.preview = false;
  // A different design written in between must not change the bytes (no process-wide counters).
  (void)write_fingers(design(33), a.path(), opt);
  (void)write_fingers(design(11, 2.0, FingerMount::flat), b.path(), opt);
  (void)write_fingers(design(33), b.path(), opt);
  for (const char* n :
       {"finger1.step", "finger1.stl", "finger1.3mf", "finger2.step", "finger2.stl", "finger2.3mf", "fingers.json"}) {
    SCOPED_TRACE(n);
    const std::string x = test::read_text(a / n), y = test::read_text(b / n);
    EXPECT_FALSE(x.empty());
    EXPECT_TRUE(x == y);
  }
  // And a different design gives different files.
  test::TempDir c("ff-finger-c");
  (void)write_fingers(design(31), c.path(), opt);
  EXPECT_FALSE(test::read_text(a / "finger2.step") == test::read_text(c / "finger2.step"));
  EXPECT_TRUE(test::read_text(a / "finger1.stl") == test::read_text(c / "finger1.stl"));  // finger 1 does not depend on d_f
}

TEST(FingerSettings, DefaultsAreBuildable) {
  const FingerShape g;
  EXPECT_DOUBLE_EQ(g.tip_radius, 1.0);
  EXPECT_DOUBLE_EQ(g.tip_height, 4.0);
  EXPECT_EQ(g.mount, FingerMount::franka);
  EXPECT_DOUBLE_EQ(g.datum_height(), 45.0);
  EXPECT_DOUBLE_EQ(g.max_d_f(), 40.0);
  EXPECT_DOUBLE_EQ(g.min_d_f(), 2.4);
  // SPEC §2's whole default design space, at the default depth, below the demo parts' δ.
  for (double d_f = 5; d_f <= 33; d_f += 2) {
    FingerDesign d = design(d_f);
    d.grasp_depth = 5.0;
    EXPECT_EQ(error_of(d), "") << d_f;
    d.shape.mount = FingerMount::flat;
    EXPECT_EQ(error_of(d), "") << d_f;
  }
  EXPECT_EQ(parse_mount("franka"), FingerMount::franka);
  EXPECT_EQ(parse_mount("flat"), FingerMount::flat);
  EXPECT_FALSE(parse_mount("robotiq").has_value());
}

// Design values that cannot be built are errors naming the value and the limit.
TEST(FingerSettings, UnbuildableValuesNameTheValueAndTheLimit) {
  EXPECT_EQ(error_of(design(50)),
            "finger.d_f: 50 mm is larger than the finger: two tips of finger.tip_radius 1 mm with 1 mm of base beyond "
            "each need d_f + 4 mm, and finger.base_length is 44 mm, so d_f can be at most 40 mm");
  EXPECT_EQ(error_of(design(40)), "");
  EXPECT_EQ(error_of(design(2)),
            "finger.d_f: 2 mm is too small: two tips of finger.tip_radius 1 mm need d_f of at least 2.4 mm to leave "
            "a 0.4 mm gap");
  EXPECT_EQ(error_of(design(-3)), "finger.d_f: expected a positive distance in mm, found -3 mm");
  EXPECT_EQ(error_of(design(33, -1)),
            "finger.tip_depth: the tip depth h_t must be positive (the tips stand h_t proud of the base face), found "
            "-1 mm");
  EXPECT_NE(error_of(design(33, 0)).find("finger.tip_depth"), std::string::npos);
  EXPECT_EQ(error_of(design(33, 12)),
            "finger.tip_depth: 12 mm is too deep for the Franka mount: the base face must stay in front of the mount "
            "block, so h_t must be less than 11 mm");
  EXPECT_EQ(error_of(design(33, 12, FingerMount::flat)), "");

  FingerDesign d = design(33);
  d.shape.tip_radius = 0;
  EXPECT_EQ(error_of(d), "finger.tip_radius: expected a positive length in mm, found 0 mm");
  d = design(33);
  d.shape.tip_radius = 30;
  EXPECT_EQ(error_of(d),
            "finger.tip_radius: 30 mm is too large: a tip 60 mm wide plus 1 mm of base each side does not fit on "
            "finger.base_length = 44 mm");
  d = design(33);
  d.shape.base_height = 3;
  EXPECT_EQ(error_of(d),
            "finger.base_height: 3 mm must exceed finger.tip_height = 4 mm: the base reaches from the tips' bottom up "
            "to the mount");
  d = design(33);
  d.grasp_depth = 50;
  EXPECT_EQ(error_of(d),
            "finger.base_height: 47 mm puts the mount 45 mm above the contact plane, but the grasps are 50 mm below "
            "the part's top (grasp_space.depth): the mount would hit the part; finger.base_height must be at least "
            "54 mm");
  d.shape.base_height = 54;
  EXPECT_EQ(error_of(d), "");

  d = design(33, 3, FingerMount::flat);
  d.shape.flat.bolts_lateral = 3;
  d.shape.flat.bolt_pitch_lateral = 20;
  EXPECT_EQ(error_of(d),
            "finger.flat.bolt_pitch_lateral: 3 holes of 6.5 mm at 20 mm need 48.5 mm across, but the flange is "
            "finger.base_length = 44 mm long");
  d.shape.flat.bolt_pitch_lateral = 5;
  EXPECT_EQ(error_of(d),
            "finger.flat.bolt_pitch_lateral: 5 mm is too small: holes of 6.5 mm need a pitch of at least 7.5 mm");
  d = design(33, 3, FingerMount::flat);
  d.shape.flat.counterbore_diameter = 3;
  EXPECT_EQ(error_of(d),
            "finger.flat.counterbore_diameter: 3 mm must exceed finger.flat.bolt_hole_diameter 3.4 mm (or be 0 for "
            "none)");
  d.shape.flat.counterbore_diameter = 0;
  EXPECT_EQ(error_of(d), "");
  d.shape.flat.bolts_depth = 3;
  EXPECT_EQ(error_of(d),
            "finger.flat.plate_depth: 12 mm is too small for 3 row(s) of 3.4 mm holes: it must be at least 17.4 mm");

  // write_fingers refuses before writing anything.
  test::TempDir dir("ff-finger-bad");
  EXPECT_THROW((void)write_fingers(design(50), dir / "out"), InputError);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_THROW((void)finger_solid_info(design(33), 3), InputError);
}

TEST(FingerFiles, UnwritableFolderNamesThePath) {
  test::TempDir dir("ff-finger-io");
  test::write_text(dir / "file", "x");
  try {
    (void)write_fingers(design(33), dir / "file" / "out");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "file" / "out").string()), std::string::npos) << e.what();
  }
}

TEST(FingerCli, WritesTheFiles) {
  test::TempDir dir("ff-finger-cli");
  const fs::path out = dir / "f";
  const auto r = test::run_fingerforge("finger --d-f 33 --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* n : {"finger1.step", "finger1.stl", "finger1.3mf", "finger2.step", "finger2.stl", "finger2.3mf",
                        "preview.png", "fingers.json"}) {
    EXPECT_TRUE(fs::exists(out / n)) << n;
  }
  EXPECT_NE(r.out.find("tip distance 33.0000 mm"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fingers for d_f = 33 mm, h_t = 3 mm (mount franka"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("STEP"), std::string::npos) << "OCCT's transfer statistics leaked: " << r.out;
  // The same design from the library gives the same bytes as the CLI.
  FingerWriteOptions opt;
  opt.preview = false;
  (void)write_fingers(design(33), dir / "lib", opt);
  EXPECT_TRUE(test::read_text(out / "finger2.step") == test::read_text(dir / "lib" / "finger2.step"));
  EXPECT_TRUE(test::read_text(out / "finger2.3mf") == test::read_text(dir / "lib" / "finger2.3mf"));

  const auto flat = test::run_fingerforge("finger --d-f 11 --tip-depth 2 --mount flat --no-preview --out '" +
                                          (dir / "flat").string() + "'");
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  EXPECT_FALSE(fs::exists(dir / "flat" / "preview.png"));
  EXPECT_TRUE(fs::exists(dir / "flat" / "finger2.3mf"));

  const auto bad = test::run_fingerforge("finger --d-f 50 --out '" + (dir / "bad").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("finger.d_f: 50 mm is larger than the finger"), std::string::npos) << bad.err;
  const auto mount = test::run_fingerforge("finger --d-f 33 --mount robotiq --out '" + (dir / "m").string() + "'");
  EXPECT_EQ(mount.exit_code, 2);
  EXPECT_NE(mount.err.find("--mount: expected 'franka' or 'flat', found 'robotiq'"), std::string::npos) << mount.err;
  const auto missing = test::run_fingerforge("finger --out '" + (dir / "x").string() + "'");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("--d-f"), std::string::npos) << missing.err;
}

// design writes the chosen design's fingers into OUT/fingers (the demo runs the same
// code); --no-fingers does not.
TEST(FingerCli, DesignWritesTheChosenFingers) {
  test::TempDir dir("ff-finger-design");
  fs::create_directories(dir / "parts");
  write_stl_binary(test::extrude_polygon(test::ellipse_polygon(40, 25, 200), 0, 20), dir / "parts" / "ellipse.stl");
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir / "parts" / "rect.stl");
  test::write_text(dir / "job.yaml",
                   "grasp_space: {theta: {from: 0, to: 3.1, step: 0.3}, y_o: {from: -4, to: 4, step: 2}}\n"
                   "finger: {d_f: [9, 17], tip_depth: 2.5}\n"
                   "parts:\n"
                   "  - {name: ellipse, file: parts/ellipse.stl, mass: 100}\n"
                   "  - {name: rect, file: parts/rect.stl, mass: 100}\n");
  const std::string job = "design '" + (dir / "job.yaml").string() + "' --no-report --threads 1 --out '";
  const auto r = test::run_fingerforge(job + (dir / "o").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = nlohmann::json::parse(test::read_text(dir / "o" / "result.json"));
  ASSERT_TRUE(result["chosen"].is_object()) << r.out;
  EXPECT_NE(r.out.find("fingers for d_f = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((dir / "o" / "fingers").string()), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_text(dir / "o" / "fingers" / "fingers.json"));
  EXPECT_EQ(j["design"]["d_f_mm"].get<double>(), result["chosen"]["d_f"].get<double>());
  EXPECT_EQ(j["design"]["tip_depth_mm"], 2.5);
  EXPECT_EQ(j["design"]["grasp_depth_mm"], 5.0);
  EXPECT_NEAR(j["fingers"][1]["measured_on_mesh"]["tip_distance_mm"].get<double>(),
              result["chosen"]["d_f"].get<double>(), 0.01);
  EXPECT_NEAR(j["fingers"][1]["measured_on_mesh"]["tip_depth_mm"].get<double>(), 2.5, 0.01);
  for (const char* n : {"finger1.step", "finger2.stl", "finger2.3mf", "preview.png"}) {
    EXPECT_TRUE(fs::exists(dir / "o" / "fingers" / n)) << n;
  }

  const auto none = test::run_fingerforge(job + (dir / "n").string() + "' --no-fingers");
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_TRUE(fs::exists(dir / "n" / "result.json"));
  EXPECT_FALSE(fs::exists(dir / "n" / "fingers"));
  EXPECT_EQ(none.out.find("fingers for"), std::string::npos) << none.out;
}

}  // namespace
}  // namespace fingerforge

namespace fingerforge {
namespace {

// The job's finger keys (core settings) and the cad defaults are one set of defaults.
TEST(FingerJobKeys, DefaultsAgreeWithTheCadDefaults) {
  const FingerShape a = finger_shape(FingerSettings{}, 33.0);
  const FingerShape b;
  EXPECT_EQ(a.tip_radius, b.tip_radius);
  EXPECT_EQ(a.tip_height, b.tip_height);
  EXPECT_EQ(a.base_length, b.base_length);
  EXPECT_EQ(a.base_width, b.base_width);
  EXPECT_EQ(a.base_height, b.base_height);
  EXPECT_EQ(a.mount, b.mount);
  EXPECT_EQ(a.flat.plate_thickness, b.flat.plate_thickness);
  EXPECT_EQ(a.flat.bolts_lateral, b.flat.bolts_lateral);
  EXPECT_EQ(a.flat.bolt_hole_diameter, b.flat.bolt_hole_diameter);
  EXPECT_EQ(a.flat.counterbore_depth, b.flat.counterbore_depth);
  EXPECT_EQ(a.tip_depth, b.tip_depth);
  EXPECT_EQ(a.d_f, b.d_f);
  ASSERT_EQ(a.tips[0].size(), b.tips[0].size());
  ASSERT_EQ(a.tips[1].size(), b.tips[1].size());
  FingerSettings flat;
  flat.shape.mount = "flat";
  EXPECT_EQ(finger_shape(flat, 33.0).mount, FingerMount::flat);
  flat.shape.mount = "gecko";
  EXPECT_THROW((void)finger_shape(flat, 33.0), InputError);
}

}  // namespace
}  // namespace fingerforge
