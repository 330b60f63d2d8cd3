// The bad-input catalogue (issue 7 item 1): each case gives the exact error (file or field
// named, what was expected, what was found) and exit status 2, never a signal; the two
// warning cases give the warning and a correct result.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include "fingerforge/part/readers.hpp"
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_.path() / "parts");
    write_stl_binary(test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15), dir_ / "parts/rect.stl");
  }
  // A job over `file` (relative to the job) with optional extra top-level YAML.
  std::string job(const std::string& file, const std::string& extra = "", const std::string& part_extra = "") {
    const fs::path p = dir_ / "job.yaml";
    test::write_text(p, extra + "finger: {d_f: [11]}\nparts:\n  - name: p\n    file: " + file + "\n    mass: 100\n" +
                            part_extra);
    return p.string();
  }
  test::CommandResult design(const std::string& job_path, const std::string& more = "") {
    return test::run_fingerforge("design '" + job_path + "' --out '" + (dir_ / "out").string() + "' " + more);
  }
  void expect_error(const test::CommandResult& r, const std::string& what) {
    EXPECT_EQ(r.signal, 0) << "killed by a signal";
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << "stderr: " << r.err;
  }
  std::string path(const std::string& rel) const { return (dir_ / rel).string(); }
  test::TempDir dir_{"ff-bad"};
};

std::string binary_stl_bytes(std::uint32_t claimed, std::size_t actual_triangles) {
  std::string s(80, '\0');
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  s.append(actual_triangles * 50, '\0');
  return s;
}

TEST_F(BadInput, TruncatedBinaryStl) {
  test::write_text(dir_ / "parts/t.stl", binary_stl_bytes(10, 3));
  expect_error(design(job("parts/t.stl")), "truncated binary STL: header says 10 triangles");
}

TEST_F(BadInput, StlCountDisagreesWithSize) {
  test::write_text(dir_ / "parts/c.stl", binary_stl_bytes(2, 5));
  expect_error(design(job("parts/c.stl")), "triangle count 2 disagrees with the file size");
}

TEST_F(BadInput, NonFiniteCoordinates) {
  test::write_text(dir_ / "parts/n.stl",
                   "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\nendloop\n"
                   "endfacet\nendsolid x\n");
  expect_error(design(job("parts/n.stl")), "not finite");
  test::write_text(dir_ / "parts/i.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n");
  expect_error(design(job("parts/i.obj")), "i.obj: line 3: vertex coordinate 'inf' is not finite");
}

TEST_F(BadInput, ZeroAreaTrianglesOnly) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  m.triangles = {{0, 1, 2}, {2, 1, 0}, {0, 2, 1}};
  write_stl_binary(m, dir_ / "parts/z.stl");
  expect_error(design(job("parts/z.stl")), "no usable triangles: all 3 faces are degenerate");
}

TEST_F(BadInput, EmptyFile) {
  test::write_text(dir_ / "parts/e.stl", "");
  expect_error(design(job("parts/e.stl")), "e.stl: the file is empty");
}

TEST_F(BadInput, DirectoryOrMissingFileAsAPart) {
  fs::create_directories(dir_ / "parts/d.stl");
  expect_error(design(job("parts/d.stl")), "d.stl: is a directory, expected a part file");
  expect_error(design(job("parts/missing.stl")), "missing.stl: no such file");
}

TEST_F(BadInput, OpenMeshWithoutCom) {
  TriangleMesh m = test::extrude_polygon(test::rectangle_polygon(60, 40), 0, 15);
  m.triangles.pop_back();
  write_stl_binary(m, dir_ / "parts/open.stl");
  expect_error(design(job("parts/open.stl")), "open.stl: the mesh is not closed and consistently oriented (3 open "
                                              "boundary edges");
}

TEST_F(BadInput, MetresDeclaredAsMmWarnsAndRunsOn) {
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(0.06, 0.04), 0, 0.015), dir_ / "parts/m.stl");
  // Read as mm the part is 0.06 mm across: loading it warns and goes on.
  const auto r = test::run_fingerforge("inspect '" + (dir_ / "parts/m.stl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE((r.out + r.err).find("the part is 0.06 mm across; if the file is in metres, set units: m (it would be 60 "
                                 "mm)"),
            std::string::npos)
      << r.out << r.err;
  // A job scaled to that size asks for a finger no one can print (issue 13): refused.
  const fs::path p = dir_ / "metres.yaml";
  test::write_text(p, "grasp_space: {depth: 0.005, y_o: {from: -0.01, to: 0.01, step: 0.001}}\n"
                      "finger: {d_f: [0.011], tip_depth: 0.003, contact_tolerance: 0.0001}\n"
                      "parts:\n  - {name: p, file: parts/m.stl, mass: 100}\n");
  expect_error(design(p.string()), "metres.yaml:2: finger.d_f: 0.011 mm is too narrow for the finger");
}

// The default job on the same part: the contact depth is outside it, and the error says which
// unit would make it fit (issue 13, usability).
TEST_F(BadInput, ContactDepthOutsideATinyPartSuggestsTheUnit) {
  write_stl_binary(test::extrude_polygon(test::rectangle_polygon(0.06, 0.04), 0, 0.015), dir_ / "parts/m.stl");
  expect_error(design(job("parts/m.stl")),
               "grasp_space.depth: 5 mm is not inside part 'p', which is 0.015 mm tall; the contact plane must cut the "
               "part; if the file is in metres, set units: m (the part would be 15 mm tall)");
}

TEST_F(BadInput, ContactDepthOutsideThePart) {
  expect_error(design(job("parts/rect.stl", "grasp_space: {depth: 15}\n")),
               "grasp_space.depth: 15 mm is not inside part 'p', which is 15 mm tall");
}

// A job key out of its range: the error names the key, the value and the rule.
TEST_F(BadInput, KeysOutOfRangeAreNamed) {
  const std::pair<const char*, const char*> cases[] = {
      {"quality: {weights: {fc: 0.3, com: 0.3, r: 0.3, v: 0.3}}\n",
       "job.yaml:1: quality.weights: the weights fc 0.3, com 0.3, r 0.3, v 0.3 sum to 1.2; they must sum to 1"},
      {"grasp_space: {theta: {from: 0, to: 1, step: 0}}\n", "grasp_space.theta.step: expected a positive step, found 0"},
      {"grasp_space: {theta: {from: 0, to: 1, step: -0.1}}\n",
       "grasp_space.theta.step: expected a positive step, found -0.1"},
      {"grasp_space: {y_o: {from: 3, to: -3, step: 1}}\n", "grasp_space.y_o: 'from' (3) is greater than 'to' (-3)"},
  };
  for (const auto& [yaml, message] : cases) {
    SCOPED_TRACE(yaml);
    expect_error(design(job("parts/rect.stl", yaml)), message);
  }
}

TEST_F(BadInput, UnknownKeyWithTheNearestSuggested) {
  expect_error(design(job("parts/rect.stl", "", "    frictoin: 0.5\n")),
               "job.yaml:6: parts[0].frictoin: unknown key 'frictoin'; did you mean 'friction'?");
}

TEST_F(BadInput, WrongType) {
  const fs::path p = dir_ / "heavy.yaml";
  test::write_text(p, "parts:\n  - name: p\n    file: parts/rect.stl\n    mass: heavy\n");
  expect_error(design(p.string()), "heavy.yaml:4: parts[0].mass: expected a number (g), found 'heavy'");
}

TEST_F(BadInput, OutputPathBelowARegularFile) {
  test::write_text(dir_ / "plain", "x");
  const auto r = test::run_fingerforge("design '" + job("parts/rect.stl") + "' --out '" + path("plain/out") + "'");
  expect_error(r, "plain/out: cannot create the output folder: " + path("plain") + " exists and is not a folder");
}

TEST_F(BadInput, StoreOfAnotherSchemaVersion) {
  const auto first = design(job("parts/rect.stl"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path("out/fingerforge.db").c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "UPDATE meta SET value='99' WHERE key='schema_version'", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  expect_error(design(job("parts/rect.stl")),
               "fingerforge.db: results store written with schema version 99; this fingerforge reads version 6");
}

// A store of an earlier schema (1: a row per pose, no attachments, no poses' finger, F_req,
// Q_hold) is migrated with a warning and the run finishes, reusing its rows. The schema-1
// store is the first run's, its rows written back in that schema's table.
TEST_F(BadInput, StoreOfTheOlderSchemaIsMigrated) {
  const auto first = design(job("parts/rect.stl"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const nlohmann::json before = nlohmann::json::parse(test::read_text(path("out/result.json")));
  std::vector<std::pair<std::int64_t, store::PoseRow>> rows;
  {
    const auto s = store::ResultsStore::open(path("out/fingerforge.db"));
    for (const std::int64_t part : s->run_parts(1)) {
      for (const store::PoseRow& r : s->rows(part)) rows.emplace_back(part, r);
    }
  }
  ASSERT_FALSE(rows.empty());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path("out/fingerforge.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "DROP TABLE pose_blocks; DROP TABLE attachments; "
                         "CREATE TABLE poses(part_id INTEGER NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL, "
                         "y_q INTEGER NOT NULL, check_id INTEGER NOT NULL, s1 REAL, s2 REAL, s3 REAL, f1 INTEGER, "
                         "f2 INTEGER, f3 INTEGER, h REAL, q_fc REAL, q_com REAL, q_r REAL, q_v REAL, q_net REAL, v REAL, "
                         "contacts BLOB, PRIMARY KEY(part_id, d_q, theta_q, y_q)) WITHOUT ROWID; "
                         "UPDATE meta SET value='1' WHERE key='schema_version'; BEGIN;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_stmt* ins = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "INSERT INTO poses(part_id, d_q, theta_q, y_q, check_id, s1, s2, s3, f1, f2, f3, h, q_fc, "
                               "q_com, q_r, q_v, q_net, v, contacts) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                               -1, &ins, nullptr),
            SQLITE_OK);
  for (const auto& [part, r] : rows) {
    sqlite3_bind_int64(ins, 1, part);
    sqlite3_bind_int64(ins, 2, r.d_q);
    sqlite3_bind_int64(ins, 3, r.theta_q);
    sqlite3_bind_int64(ins, 4, r.y_q);
    sqlite3_bind_int64(ins, 5, static_cast<int>(r.check));
    if (r.check == Check::feasible) {
      for (int k = 0; k < 3; ++k) {
        sqlite3_bind_double(ins, 6 + k, r.s[k]);
        sqlite3_bind_int64(ins, 9 + k, r.face[k]);
      }
      sqlite3_bind_double(ins, 12, r.h);
      const double m[6] = {r.m.q_fc, r.m.q_com, r.m.q_r, r.m.q_v, r.m.q_net, r.m.v};
      for (int k = 0; k < 6; ++k) sqlite3_bind_double(ins, 13 + k, m[k]);
      double c[18];
      for (int k = 0; k < 3; ++k) {
        for (int j = 0; j < 3; ++j) {
          c[6 * k + j] = r.contacts[k].p_O[j];
          c[6 * k + 3 + j] = r.contacts[k].n_O[j];
        }
      }
      sqlite3_bind_blob(ins, 19, c, sizeof c, SQLITE_TRANSIENT);
    }
    ASSERT_EQ(sqlite3_step(ins), SQLITE_DONE);
    sqlite3_reset(ins);
    sqlite3_clear_bindings(ins);
  }
  sqlite3_finalize(ins);
  ASSERT_EQ(sqlite3_exec(db, "COMMIT;", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  const auto r = design(job("parts/rect.stl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + path("out/fingerforge.db") + ": results store migrated from schema version 1 to 6 ("),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("; 0 rows computed,"), std::string::npos) << r.out;
  // The same answer from the migrated rows (schema 1 had no F_req: this job's rows are
  // physical ones written back without it, so only F_req and Q_hold differ).
  const nlohmann::json after = nlohmann::json::parse(test::read_text(path("out/result.json")));
  EXPECT_EQ(after.at("chosen"), before.at("chosen"));
  ASSERT_EQ(after.at("designs").size(), before.at("designs").size());
  for (std::size_t i = 0; i < before.at("designs").size(); ++i) {
    EXPECT_EQ(after["designs"][i].at("fs"), before["designs"][i].at("fs"));
    EXPECT_EQ(after["designs"][i]["parts"][0].at("best").at("q_net"), before["designs"][i]["parts"][0].at("best").at("q_net"));
  }
}

// Physical nonsense is refused with the field, the value and the limit (issue 13 item 4).
TEST_F(BadInput, MassBeyondTenTonnes) {
  const fs::path p = dir_ / "heavy.yaml";
  test::write_text(p, "parts:\n  - name: p\n    file: parts/rect.stl\n    mass: 1e12\n");
  const auto r = design(p.string());
  expect_error(r, "heavy.yaml:4: parts[0].mass: expected at most 10000000 g (10 t), found 1e12 g\n");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "fingerforge.db"));
}

TEST_F(BadInput, FrictionBeyondTen) {
  expect_error(design(job("parts/rect.stl", "", "    friction: 1e9\n")),
               "job.yaml:6: parts[0].friction: expected µ ≤ 10, found 1e9\n");
}

TEST_F(BadInput, ScaleNotPositive) {
  expect_error(design(job("parts/rect.stl", "", "    scale: 0\n")),
               "job.yaml:6: parts[0].scale: expected a factor > 0, found 0\n");
}

TEST_F(BadInput, InspectDensityBeyondAnyMaterial) {
  const auto r = test::run_fingerforge("inspect '" + path("parts/rect.stl") + "' --density 7850");
  expect_error(r, "--density: expected at most 100 g/cm³ (osmium, the densest element, is 22.6), found 7850 g/cm³; "
                  "a density in kg/m³ is 1000 times its value in g/cm³");
}

}  // namespace
}  // namespace fingerforge
