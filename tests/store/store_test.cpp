// The results store: bitwise round trips, reuse, provenance, and clear refusals.
#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <random>
#include <tuple>

#include <sqlite3.h>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/rules.hpp"
#include "fingerforge/store/store.hpp"
#include "support/support.hpp"

namespace fingerforge::store {
namespace {

PoseRow feasible_row(int i) {
  PoseRow r;
  r.d_q = quantize6(11);
  r.theta_q = quantize6(0.1 * i);
  r.y_q = quantize6(-3);
  r.check = Check::feasible;
  r.s = {-30.123456789, 29.9, 29.95 + 1e-13 * i};
  r.face = {1, 2, 3};
  r.h = 0.75;
  r.m = {0.75, 2.0 / 3, 0.9, 0.2389, 0.1 + 1e-15 * i, 1234.5};  // q_fc, q_com, q_r, q_v, q_net, v
  r.has_contacts = true;
  r.contacts[0] = {Vec3(-30, 1, 2), Vec3(1, 0, 0)};
  r.contacts[1] = {Vec3(30, 6.5, 2), Vec3(-1, 0, 0)};
  r.contacts[2] = {Vec3(30, -4.5, 2), Vec3(-0.6, 0.8, 0)};
  return r;
}

PartRecord part_record(const std::string& key) {
  PartRecord p;
  p.cache_key = key;
  p.name = "housing";
  p.file = "parts/housing.step";
  p.info_json = "{\"volume\": 1}";
  p.warnings_json = "[]";
  p.section = {0, 0, 1, 0, 1, 0, 1, 1};
  return p;
}

TEST(Store, RowsRoundTripBitwise) {
  test::TempDir dir("ff-store");
  auto s = ResultsStore::open(dir / "r.db");
  const std::int64_t id = s->part_id(part_record("abc"));
  EXPECT_EQ(s->part_id(part_record("abc")), id);
  std::vector<PoseRow> rows;
  for (int i = 0; i < 50; ++i) rows.push_back(feasible_row(i));
  PoseRow miss;
  miss.theta_q = quantize6(7);
  miss.check = Check::no_contact;
  rows.push_back(miss);
  s->insert(id, rows);
  s->insert(id, rows);  // again: kept once
  EXPECT_EQ(s->row_count(id), 51u);
  const auto back = s->rows(id);
  ASSERT_EQ(back.size(), 51u);
  for (const PoseRow& r : back) {
    if (r.check == Check::no_contact) {
      EXPECT_FALSE(r.has_contacts);
      continue;
    }
    const int i = static_cast<int>(std::llround(r.theta_q / 1e5));
    const PoseRow e = feasible_row(i);
    EXPECT_EQ(r.s, e.s);
    EXPECT_EQ(r.m.q_net, e.m.q_net);
    EXPECT_EQ(r.contacts[2].n_O, e.contacts[2].n_O);
    EXPECT_EQ(r.face, e.face);
  }
  const auto p = s->part(id);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->section, (std::vector<double>{0, 0, 1, 0, 1, 0, 1, 1}));
  EXPECT_TRUE(s->integrity_ok());
}

// Schema 5's blocks against a plain map of what was inserted: 40 seeded batches of rows of
// every check, over overlapping (design, θ) blocks with other y_o sets (merged into the
// stored block) and rows inserted again (the first stays). Rich rows (feasible, hold) come
// back bit for bit, the others with their key and check; the θ-range query agrees.
TEST(Store, BlocksMatchAReferenceOverSeededBatches) {
  test::TempDir dir("ff-store");
  auto s = ResultsStore::open(dir / "r.db");
  const std::int64_t id = s->part_id(part_record("blocks"));
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-50, 50);
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, PoseRow> want;
  for (int batch = 0; batch < 40; ++batch) {
    std::vector<PoseRow> rows;
    const int n = static_cast<int>(rng() % 300);
    for (int i = 0; i < n; ++i) {
      PoseRow r;
      r.d_q = quantize6(5 + 2 * static_cast<double>(rng() % 3));
      r.theta_q = quantize6(0.1 * static_cast<double>(rng() % 12));
      r.y_q = quantize6(-10 + 0.5 * static_cast<double>(rng() % 41));
      r.check = static_cast<Check>(rng() % kNumChecks);
      r.s = {u(rng), u(rng), u(rng)};
      r.face = {static_cast<std::uint32_t>(rng()), 2, static_cast<std::uint32_t>(rng() % 9)};
      r.h = u(rng);
      r.finger = static_cast<std::uint8_t>(rng() % 3);
      r.m = {u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng), u(rng)};
      if (rng() % 7 == 0) r.m.f_req = std::numeric_limits<double>::infinity();
      r.has_contacts = r.check != Check::no_contact;
      for (Contact& c : r.contacts) c = {Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)).normalized()};
      rows.push_back(r);
      want.emplace(std::make_tuple(r.d_q, r.theta_q, r.y_q), r);  // the first of a key stays
    }
    s->insert(id, rows);
  }
  const std::vector<PoseRow> back = s->rows(id);
  ASSERT_EQ(back.size(), want.size());
  EXPECT_EQ(s->row_count(id), want.size());
  std::size_t rich = 0;
  auto it = want.begin();
  for (const PoseRow& r : back) {
    const PoseRow& e = it->second;
    ASSERT_EQ(std::make_tuple(r.d_q, r.theta_q, r.y_q), it->first);
    ASSERT_EQ(r.check, e.check);
    ++it;
    if (e.check != Check::feasible && e.check != Check::hold) {
      EXPECT_FALSE(r.has_contacts);
      EXPECT_EQ(r.h, 0.0);
      continue;
    }
    ++rich;
    EXPECT_EQ(r.s, e.s);
    EXPECT_EQ(r.face, e.face);
    EXPECT_EQ(r.h, e.h);
    EXPECT_EQ(r.finger, e.finger);
    EXPECT_EQ(r.m.q_fc, e.m.q_fc);
    EXPECT_EQ(r.m.q_com, e.m.q_com);
    EXPECT_EQ(r.m.q_r, e.m.q_r);
    EXPECT_EQ(r.m.q_v, e.m.q_v);
    EXPECT_EQ(r.m.q_net, e.m.q_net);
    EXPECT_EQ(r.m.v, e.m.v);
    EXPECT_EQ(r.m.f_req, e.m.f_req);
    EXPECT_EQ(r.m.q_hold, e.m.q_hold);
    EXPECT_EQ(r.has_contacts, e.has_contacts);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(r.contacts[k].p_O, e.contacts[k].p_O);
      EXPECT_EQ(r.contacts[k].n_O, e.contacts[k].n_O);
    }
  }
  EXPECT_GT(rich, 200u);
  // One design, θ in [0.2, 0.5]: the same rows as the reference's, in (θ, y_o) order.
  const auto part = s->rows(id, quantize6(7), quantize6(0.2), quantize6(0.5));
  std::vector<std::tuple<std::int64_t, std::int64_t, std::int64_t>> keys, ref;
  for (const PoseRow& r : part) keys.emplace_back(r.d_q, r.theta_q, r.y_q);
  for (const auto& [k, r] : want) {
    if (std::get<0>(k) == quantize6(7) && std::get<1>(k) >= quantize6(0.2) && std::get<1>(k) <= quantize6(0.5)) {
      ref.push_back(k);
    }
  }
  EXPECT_EQ(keys, ref);
  EXPECT_FALSE(keys.empty());
  EXPECT_TRUE(s->integrity_ok());
}

// A damaged block (a truncated blob, bytes that are not zlib, a count that does not fit) is an
// InputError naming the store, never a crash or a wrong row.
TEST(Store, DamagedBlockIsAnErrorNamingTheStore) {
  test::TempDir dir("ff-store");
  const auto path = dir / "r.db";
  std::int64_t id = 0;
  {
    auto s = ResultsStore::open(path);
    id = s->part_id(part_record("dmg"));
    std::vector<PoseRow> rows;
    for (int i = 0; i < 5; ++i) rows.push_back(feasible_row(i));
    s->insert(id, rows);
  }
  for (const char* damage : {"UPDATE pose_blocks SET data = substr(data, 1, length(data) - 3)",
                             "UPDATE pose_blocks SET data = x'01ff0102030405'",
                             "UPDATE pose_blocks SET data = x'02'", "UPDATE pose_blocks SET data = x''"}) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, damage, nullptr, nullptr, nullptr), SQLITE_OK) << damage;
    sqlite3_close(db);
    auto s = ResultsStore::open(path);
    try {
      (void)s->rows(id);
      FAIL() << damage << ": read back";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path.string() + ": a stored pose block is damaged"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Store, RunsRecordProvenance) {
  test::TempDir dir("ff-store");
  auto s = ResultsStore::open(dir / "r.db");
  EXPECT_FALSE(s->latest_finished_run().has_value());
  RunRecord run;
  run.started = utc_now();
  run.version = "0.1.0";
  run.git_revision = "abc123";
  run.job_path = "job.yaml";
  run.settings_json = "{}";
  run.seed = 42;
  const std::int64_t a = s->begin_run(run);
  const std::int64_t b = s->begin_run(run);
  s->add_run_part(a, s->part_id(part_record("k")), 0);
  s->finish_run(a, "{\"chosen\": null}");
  EXPECT_EQ(s->latest_finished_run(), a);  // b never finished
  const auto r = s->run(a);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->seed, 42u);
  EXPECT_EQ(r->git_revision, "abc123");
  EXPECT_EQ(r->result_json, "{\"chosen\": null}");
  EXPECT_FALSE(r->finished.empty());
  EXPECT_TRUE(s->run(b)->finished.empty());
  EXPECT_EQ(s->run_parts(a).size(), 1u);
}

TEST(Store, RefusesOtherSchemaVersionsAndForeignFiles) {
  test::TempDir dir("ff-store");
  { auto s = ResultsStore::open(dir / "old.db"); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "old.db").c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "UPDATE meta SET value='0' WHERE key='schema_version'", nullptr, nullptr, nullptr);
  sqlite3_exec(db, "CREATE TABLE x(a)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  try {
    (void)ResultsStore::open(dir / "old.db");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 0; this fingerforge reads version 6"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(sqlite3_open((dir / "other.db").c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE stuff(a)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_THROW((void)ResultsStore::open(dir / "other.db"), InputError);
  test::write_text(dir / "text.db", "this is not a database at all, just some text that is long enough");
  try {
    (void)ResultsStore::open(dir / "text.db");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a fingerforge results store"), std::string::npos) << e.what();
  }
  // Below a regular file (permission bits do not stop root).
  test::write_text(dir / "file", "x");
  EXPECT_THROW((void)ResultsStore::open(dir / "file" / "r.db"), InputError);
}


// Attachments (schema 2): binary data round-trips, a second put replaces, names are per run.
TEST(Store, AttachmentsRoundTripPerRun) {
  test::TempDir dir("ff-store");
  auto s = ResultsStore::open(dir / "a.db");
  EXPECT_EQ(s->migrated_from(), 0);
  RunRecord r;
  r.started = "2026-01-01T00:00:00Z";
  const std::int64_t a = s->begin_run(r), b = s->begin_run(r);
  const std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  s->put_attachment(a, "fingers/preview.png", png);
  s->put_attachment(a, "fingers/fingers.json", "{}");
  ASSERT_TRUE(s->attachment(a, "fingers/preview.png"));
  EXPECT_EQ(*s->attachment(a, "fingers/preview.png"), png);
  EXPECT_EQ(s->attachment(a, "fingers/preview.png")->size(), 16u);
  EXPECT_FALSE(s->attachment(b, "fingers/preview.png"));
  EXPECT_FALSE(s->attachment(a, "validation.json"));
  s->put_attachment(a, "fingers/fingers.json", "{\"x\": 1}");
  EXPECT_EQ(*s->attachment(a, "fingers/fingers.json"), "{\"x\": 1}");
  EXPECT_EQ(s->attachment_names(a), (std::vector<std::string>{"fingers/fingers.json", "fingers/preview.png"}));
  EXPECT_TRUE(s->attachment_names(b).empty());
  s->put_attachment(b, "empty", "");
  ASSERT_TRUE(s->attachment(b, "empty"));
  EXPECT_TRUE(s->attachment(b, "empty")->empty());
  s->remove_attachment(a, "fingers/preview.png");
  s->remove_attachment(a, "not there");
  EXPECT_EQ(s->attachment_names(a), (std::vector<std::string>{"fingers/fingers.json"}));
  EXPECT_TRUE(s->attachment(b, "empty"));
}

// A schema-1 store (no attachments table) is migrated in place, its runs kept.
// The schema of version 2 (before the poses' finger column), written by hand as that version
// did; version 1 is the same without the attachments table.
const char* kSchemaV2 = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE parts(
  id INTEGER PRIMARY KEY, cache_key TEXT UNIQUE NOT NULL, name TEXT NOT NULL, file TEXT NOT NULL,
  info_json TEXT NOT NULL, warnings_json TEXT NOT NULL, section BLOB);
CREATE TABLE poses(
  part_id INTEGER NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL, y_q INTEGER NOT NULL,
  check_id INTEGER NOT NULL, s1 REAL, s2 REAL, s3 REAL, f1 INTEGER, f2 INTEGER, f3 INTEGER, h REAL,
  q_fc REAL, q_com REAL, q_r REAL, q_v REAL, q_net REAL, v REAL, contacts BLOB,
  PRIMARY KEY(part_id, d_q, theta_q, y_q)) WITHOUT ROWID;
CREATE TABLE runs(
  id INTEGER PRIMARY KEY, started TEXT NOT NULL, finished TEXT, version TEXT NOT NULL, git_revision TEXT NOT NULL,
  job_path TEXT NOT NULL, settings_json TEXT NOT NULL, seed INTEGER NOT NULL, schema_version INTEGER NOT NULL,
  result_json TEXT);
CREATE TABLE run_parts(
  run_id INTEGER NOT NULL, part_id INTEGER NOT NULL, position INTEGER NOT NULL, PRIMARY KEY(run_id, position));
CREATE TABLE attachments(
  run_id INTEGER NOT NULL, name TEXT NOT NULL, data BLOB NOT NULL, PRIMARY KEY(run_id, name));
INSERT INTO meta VALUES('schema_version', '2');
INSERT INTO parts VALUES(1, 'k', 'p', 'p.stl', '{}', '[]', NULL);
INSERT INTO poses(part_id, d_q, theta_q, y_q, check_id, s1, s2, s3, f1, f2, f3, h)
  VALUES(1, 11000000, 0, 0, 3, -1.5, 2, 2, 4, 5, 6, 7.25);
INSERT INTO poses(part_id, d_q, theta_q, y_q, check_id, s1, s2, s3, f1, f2, f3, h, q_fc, q_com, q_r, q_v, q_net, v,
  contacts)
  VALUES(1, 11000000, 0, -2000000, 0, -30.25, 29.5, 29.75, 7, 8, 9, 0.5, 0.75, 0.625, 0.9, 0.2389, 0.1000000000000001,
  1234.5, zeroblob(144));
INSERT INTO runs VALUES(1, '2026-01-01T00:00:00Z', '2026-01-01T00:00:01Z', '0.1.0', 'x', 'j.yaml', '{}', 0, 2,
  '{"chosen": null}');
)sql";

void write_old_store(const std::filesystem::path& path, int version) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, kSchemaV2, nullptr, nullptr, nullptr), SQLITE_OK);
  if (version == 1) {
    ASSERT_EQ(sqlite3_exec(db, "DROP TABLE attachments; UPDATE meta SET value='1' WHERE key='schema_version'", nullptr,
                           nullptr, nullptr),
              SQLITE_OK);
  }
  if (version >= 3) {  // version 3 added the poses' finger column
    ASSERT_EQ(sqlite3_exec(db, "ALTER TABLE poses ADD COLUMN finger INTEGER; UPDATE meta SET value='3' WHERE key='schema_version'",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
  }
  if (version == 4) {  // and version 4 their F_req and Q_hold
    ASSERT_EQ(sqlite3_exec(db,
                           "ALTER TABLE poses ADD COLUMN f_req REAL; ALTER TABLE poses ADD COLUMN q_hold REAL; "
                           "UPDATE poses SET finger = 1, f_req = 12.5, q_hold = 0.8214285714285714 WHERE check_id = 0; "
                           "UPDATE meta SET value='4' WHERE key='schema_version'",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
  }
  sqlite3_close(db);
}

// Stores of schema 1 to 4 (a row per pose) are migrated in place to schema 5's blocks: the
// runs are kept, a feasible pose reads back bit for bit, a rejected one with its check only.
TEST(Store, MigratesSchemaOneToFourInPlace) {
  for (const int version : {1, 2, 3, 4}) {
    test::TempDir dir("ff-store");
    const auto path = dir / "old.db";
    write_old_store(path, version);
    {
      auto s = ResultsStore::open(path);
      EXPECT_EQ(s->migrated_from(), version);
      ASSERT_TRUE(s->run(1));
      EXPECT_EQ(s->run(1)->result_json, "{\"chosen\": null}");
      EXPECT_EQ(s->run(1)->schema_version, 2);  // the run says which schema wrote it
      const auto rows = s->rows(1);
      ASSERT_EQ(rows.size(), 2u);
      EXPECT_EQ(s->row_count(1), 2u);
      // In key order: y_q −2 then 0.
      const PoseRow& old = rows[0];
      EXPECT_EQ(old.y_q, -2000000);
      EXPECT_EQ(old.check, Check::feasible);
      EXPECT_EQ(old.s, (std::array<double, 4>{-30.25, 29.5, 29.75, 0.0}));
      EXPECT_EQ(old.face, (std::array<std::uint32_t, 4>{7, 8, 9, 0}));
      EXPECT_EQ(old.h, 0.5);
      EXPECT_EQ(old.m.q_net, 0.1000000000000001);
      EXPECT_EQ(old.m.v, 1234.5);
      EXPECT_TRUE(old.has_contacts);
      EXPECT_EQ(old.contacts[2].n_O, Vec3::Zero());
      EXPECT_EQ(old.finger, version == 4 ? 1 : 0);
      EXPECT_EQ(old.m.f_req, version == 4 ? 12.5 : 0.0);  // before 4 no hold check ran
      EXPECT_EQ(old.m.q_hold, version == 4 ? 0.8214285714285714 : 0.0);
      // The rejected pose: its check, nothing else (no run reads more of it).
      EXPECT_EQ(rows[1].check, Check::base_collision);
      EXPECT_EQ(rows[1].y_q, 0);
      EXPECT_EQ(rows[1].h, 0.0);
      EXPECT_FALSE(rows[1].has_contacts);
      {
        sqlite3* raw = nullptr;
        ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
        sqlite3_stmt* q = nullptr;
        ASSERT_EQ(sqlite3_prepare_v2(raw, "SELECT count(*) FROM sqlite_master WHERE name = 'poses'", -1, &q, nullptr),
                  SQLITE_OK);
        ASSERT_EQ(sqlite3_step(q), SQLITE_ROW);
        EXPECT_EQ(sqlite3_column_int(q, 0), 0) << "the old poses table is dropped";
        sqlite3_finalize(q);
        sqlite3_close(raw);
      }
      // New rows: a finger collision keeps its check; the hold check's rows their F_req and
      // Q_hold, ∞ included.
      PoseRow r;
      r.d_q = 11000000;
      r.theta_q = 1;
      r.check = Check::finger_collision;
      r.h = 4;
      r.finger = 2;
      s->insert(1, {r});
      EXPECT_EQ(s->rows(1, 11000000, 1, 1).at(0).check, Check::finger_collision);
      PoseRow h = r;
      h.theta_q = 2;
      h.check = Check::hold;
      h.m.f_req = std::numeric_limits<double>::infinity();
      PoseRow f = r;
      f.theta_q = 3;
      f.check = Check::feasible;
      f.m.f_req = 12.5;
      f.m.q_hold = 0.8214285714285714;
      s->insert(1, {h, f});
      EXPECT_EQ(s->rows(1, 11000000, 2, 2).at(0).m.f_req, std::numeric_limits<double>::infinity());
      EXPECT_EQ(s->rows(1, 11000000, 2, 2).at(0).m.q_hold, 0.0);
      EXPECT_EQ(s->rows(1, 11000000, 3, 3).at(0).m.f_req, 12.5);
      EXPECT_EQ(s->rows(1, 11000000, 3, 3).at(0).m.q_hold, 0.8214285714285714);
      s->put_attachment(1, "x", "y");
      EXPECT_EQ(*s->attachment(1, "x"), "y");
      EXPECT_TRUE(s->integrity_ok());
    }
    auto again = ResultsStore::open(path);
    EXPECT_EQ(again->migrated_from(), 0);
    EXPECT_EQ(*again->attachment(1, "x"), "y");
  }
}

// Schema 6 (issue 17 §1) keys blocks and ε by the design beyond d_f: rows of the same (d_f, θ,
// y_o) under two design keys are two rows, each read back under its own key.
TEST(Store, RowsOfDesignsBeyondDfAreKeyedApart) {
  test::TempDir dir("ff-store");
  auto s = ResultsStore::open(dir / "r.db");
  const std::int64_t id = s->part_id(part_record("abc"));
  PoseRow paper = feasible_row(1);
  PoseRow offset = feasible_row(1);
  offset.design = "o=2000000;t=1";
  offset.m.q_net = 0.5;
  s->insert(id, {paper, offset});
  EXPECT_EQ(s->row_count(id), 2u);
  const auto a = s->rows(id, paper.d_q, paper.theta_q, paper.theta_q);
  const auto b = s->rows(id, offset.design, offset.d_q, offset.theta_q, offset.theta_q);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].design, "");
  EXPECT_EQ(a[0].m.q_net, paper.m.q_net);
  EXPECT_EQ(b[0].design, offset.design);
  EXPECT_EQ(b[0].m.q_net, 0.5);
  EXPECT_TRUE(s->rows(id, "o=1;t=1", paper.d_q, paper.theta_q, paper.theta_q).empty());
  s->put_epsilons(id, 8, 20.0, {{paper.d_q, paper.theta_q, paper.y_q, 0.125, ""},
                                {offset.d_q, offset.theta_q, offset.y_q, 0.25, offset.design}});
  const auto e = s->epsilons(id, 8, 20.0);
  ASSERT_EQ(e.size(), 2u);
  std::map<std::string, double> by_key;
  for (const StoredEpsilon& x : e) by_key[x.design] = x.epsilon;
  EXPECT_EQ(by_key.at(""), 0.125);
  EXPECT_EQ(by_key.at(offset.design), 0.25);
}

// A schema-5 store (blocks and ε without the design key) is migrated in place: every row and ε
// becomes the paper finger's (key ''), bit for bit, and new designs' rows go beside them.
TEST(Store, MigratesSchemaFiveToSixInPlace) {
  test::TempDir dir("ff-store");
  const auto path = dir / "five.db";
  {
    auto s = ResultsStore::open(path);
    const std::int64_t id = s->part_id(part_record("abc"));
    std::vector<PoseRow> rows;
    for (int i = 0; i < 5; ++i) rows.push_back(feasible_row(i));
    s->insert(id, rows);
    s->put_epsilons(id, 8, 20.0, {{rows[0].d_q, rows[0].theta_q, rows[0].y_q, 0.125, ""}});
  }
  {  // back to schema 5's tables, as a version-5 fingerforge wrote them
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    const char* to5 = R"sql(
CREATE TABLE b5(part_id INTEGER NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL, count INTEGER NOT NULL,
  data BLOB NOT NULL, PRIMARY KEY(part_id, d_q, theta_q)) WITHOUT ROWID;
INSERT INTO b5 SELECT part_id, d_q, theta_q, count, data FROM pose_blocks;
DROP TABLE pose_blocks; ALTER TABLE b5 RENAME TO pose_blocks;
CREATE TABLE e5(part_id INTEGER NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL, y_q INTEGER NOT NULL,
  cone_edges INTEGER NOT NULL, torque_scale REAL NOT NULL, epsilon REAL NOT NULL,
  PRIMARY KEY(part_id, d_q, theta_q, y_q, cone_edges, torque_scale)) WITHOUT ROWID;
INSERT INTO e5 SELECT part_id, d_q, theta_q, y_q, cone_edges, torque_scale, epsilon FROM epsilons;
DROP TABLE epsilons; ALTER TABLE e5 RENAME TO epsilons;
UPDATE meta SET value='5' WHERE key='schema_version';
)sql";
    ASSERT_EQ(sqlite3_exec(db, to5, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  auto s = ResultsStore::open(path);
  EXPECT_EQ(s->migrated_from(), 5);
  const auto back = s->rows(1);
  ASSERT_EQ(back.size(), 5u);
  for (const PoseRow& r : back) {
    const int i = static_cast<int>(std::llround(r.theta_q / 1e5));
    const PoseRow e = feasible_row(i);
    EXPECT_EQ(r.design, "");
    EXPECT_EQ(r.s, e.s);
    EXPECT_EQ(r.m.q_net, e.m.q_net);
    EXPECT_EQ(r.contacts[2].n_O, e.contacts[2].n_O);
  }
  const auto eps = s->epsilons(1, 8, 20.0);
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_EQ(eps[0].epsilon, 0.125);
  EXPECT_EQ(eps[0].design, "");
  PoseRow two = feasible_row(0);
  two.design = "o=0;t=2;d1=11000000";
  s->insert(1, {two});
  EXPECT_EQ(s->row_count(1), 6u);
  EXPECT_TRUE(s->integrity_ok());
  EXPECT_EQ(ResultsStore::open(path)->migrated_from(), 0);
}

}  // namespace
}  // namespace fingerforge::store
