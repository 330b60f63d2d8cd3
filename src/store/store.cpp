// The SQLite results store.
#include "fingerforge/store/store.hpp"

#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <ctime>

#include "fingerforge/core/error.hpp"

namespace fingerforge::store {

namespace fs = std::filesystem;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS parts(
  id INTEGER PRIMARY KEY, cache_key TEXT UNIQUE NOT NULL, name TEXT NOT NULL, file TEXT NOT NULL,
  info_json TEXT NOT NULL, warnings_json TEXT NOT NULL, section BLOB);
CREATE TABLE IF NOT EXISTS poses(
  part_id INTEGER NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL, y_q INTEGER NOT NULL,
  check_id INTEGER NOT NULL, s1 REAL, s2 REAL, s3 REAL, f1 INTEGER, f2 INTEGER, f3 INTEGER, h REAL,
  q_fc REAL, q_com REAL, q_r REAL, q_v REAL, q_net REAL, v REAL, contacts BLOB, finger INTEGER,
  f_req REAL, q_hold REAL,
  PRIMARY KEY(part_id, d_q, theta_q, y_q)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS runs(
  id INTEGER PRIMARY KEY, started TEXT NOT NULL, finished TEXT, version TEXT NOT NULL, git_revision TEXT NOT NULL,
  job_path TEXT NOT NULL, settings_json TEXT NOT NULL, seed INTEGER NOT NULL, schema_version INTEGER NOT NULL,
  result_json TEXT);
CREATE TABLE IF NOT EXISTS run_parts(
  run_id INTEGER NOT NULL, part_id INTEGER NOT NULL, position INTEGER NOT NULL, PRIMARY KEY(run_id, position));
CREATE TABLE IF NOT EXISTS attachments(
  run_id INTEGER NOT NULL, name TEXT NOT NULL, data BLOB NOT NULL, PRIMARY KEY(run_id, name));
)sql";

// Schema 1 → 2 added the attachments table (files that belong to a run, such as the finger
// preview); nothing else changed, so the migration is creating it.
const char* kMigrate1To2 = R"sql(
CREATE TABLE IF NOT EXISTS attachments(
  run_id INTEGER NOT NULL, name TEXT NOT NULL, data BLOB NOT NULL, PRIMARY KEY(run_id, name));
UPDATE meta SET value='2' WHERE key='schema_version';
)sql";

// Schema 2 → 3 added the finger of a finger-collision depth (method physical, SPEC §11.2);
// older rows are the paper's, whose check 3 names no finger, so NULL is their value.
const char* kMigrate2To3 = R"sql(
ALTER TABLE poses ADD COLUMN finger INTEGER;
UPDATE meta SET value='3' WHERE key='schema_version';
)sql";

// Schema 3 → 4 added the hold check's F_req and Q_hold (method physical, SPEC §11.3); older
// rows never ran it (paper rows never do; older physical rows are keyed apart, design/run.cpp),
// so NULL is their value.
const char* kMigrate3To4 = R"sql(
ALTER TABLE poses ADD COLUMN f_req REAL;
ALTER TABLE poses ADD COLUMN q_hold REAL;
UPDATE meta SET value='4' WHERE key='schema_version';
)sql";

class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql, const std::string& where) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) {
      throw InputError(where + ": cannot prepare a query: " + sqlite3_errmsg(db));
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  sqlite3_stmt* get() { return s_; }
  void bind(int i, std::int64_t v) { sqlite3_bind_int64(s_, i, v); }
  void bind(int i, double v) { sqlite3_bind_double(s_, i, v); }
  void bind(int i, const std::string& v) { sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT); }
  void bind_blob(int i, const void* p, std::size_t n) { sqlite3_bind_blob(s_, i, p, static_cast<int>(n), SQLITE_TRANSIENT); }
  void bind_null(int i) { sqlite3_bind_null(s_, i); }
  bool step(const std::string& where) {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError(where + ": database error: " + sqlite3_errmsg(db_));
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  std::int64_t i64(int c) { return sqlite3_column_int64(s_, c); }
  double f64(int c) { return sqlite3_column_double(s_, c); }
  std::string text(int c) {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s_, c)))
             : std::string();
  }
  bool is_null(int c) { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  const void* blob(int c, std::size_t& n) {
    n = static_cast<std::size_t>(sqlite3_column_bytes(s_, c));
    return sqlite3_column_blob(s_, c);
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace

struct ResultsStore::Impl {
  sqlite3* db = nullptr;
  std::string where;
  void exec(const char* sql) const {
    char* err = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : "unknown error";
      sqlite3_free(err);
      throw InputError(where + ": database error: " + msg);
    }
  }
  ~Impl() {
    if (db) sqlite3_close(db);
  }
};

std::unique_ptr<ResultsStore> ResultsStore::open(const fs::path& path) {
  std::unique_ptr<ResultsStore> s(new ResultsStore());
  s->path_ = path;
  s->impl_ = std::make_unique<Impl>();
  Impl& im = *s->impl_;
  im.where = path.string();
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(im.where + ": is a directory, expected a results store file");
  const fs::path parent = path.parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError(im.where + ": the folder " + parent.string() + " does not exist or is not a folder");
  }
  if (sqlite3_open_v2(path.c_str(), &im.db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    throw InputError(im.where + ": cannot open the results store: " +
                     (im.db ? sqlite3_errmsg(im.db) : std::string("out of memory")));
  }
  sqlite3_busy_timeout(im.db, 60000);
  try {
    im.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  } catch (const InputError& e) {
    throw InputError(im.where + ": not a fingerforge results store (SQLite could not open it: " +
                     std::string(e.what()).substr(im.where.size() + 2) + ")");
  }
  im.exec("BEGIN IMMEDIATE;");
  try {
    // An existing store must be ours and of this schema version.
    Stmt q(im.db, "SELECT name FROM sqlite_master WHERE type='table' AND name='meta'", im.where);
    const bool has_meta = q.step(im.where);
    Stmt any(im.db, "SELECT count(*) FROM sqlite_master", im.where);
    any.step(im.where);
    const bool empty = any.i64(0) == 0;
    if (!has_meta && !empty) {
      throw InputError(im.where + ": is an SQLite file but not a fingerforge results store; give another --db");
    }
    if (has_meta) {
      Stmt v(im.db, "SELECT value FROM meta WHERE key='schema_version'", im.where);
      int found = -1;
      if (v.step(im.where)) {
        try {
          found = std::stoi(v.text(0));
        } catch (const std::exception&) {
          found = -1;
        }
      }
      if (found >= 1 && found <= 3) {
        if (found == 1) im.exec(kMigrate1To2);
        if (found <= 2) im.exec(kMigrate2To3);
        im.exec(kMigrate3To4);
        s->migrated_from_ = found;
        found = kSchemaVersion;
      }
      if (found != kSchemaVersion) {
        throw InputError(im.where + ": results store written with schema version " + std::to_string(found) +
                         "; this fingerforge reads version " + std::to_string(kSchemaVersion) +
                         " and does not migrate it: move the file away (its runs stay readable by the version that "
                         "wrote it) or give another --db");
      }
    }
    im.exec(kSchema);
    if (!has_meta) {
      Stmt ins(im.db, "INSERT INTO meta(key, value) VALUES('schema_version', ?)", im.where);
      ins.bind(1, std::to_string(kSchemaVersion));
      ins.step(im.where);
    }
    im.exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(im.db, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
  return s;
}

ResultsStore::~ResultsStore() = default;

std::int64_t ResultsStore::part_id(const PartRecord& p) {
  Impl& im = *impl_;
  {
    Stmt q(im.db, "SELECT id FROM parts WHERE cache_key = ?", im.where);
    q.bind(1, p.cache_key);
    if (q.step(im.where)) return q.i64(0);
  }
  Stmt ins(im.db,
           "INSERT OR IGNORE INTO parts(cache_key, name, file, info_json, warnings_json, section) VALUES(?,?,?,?,?,?)",
           im.where);
  ins.bind(1, p.cache_key);
  ins.bind(2, p.name);
  ins.bind(3, p.file);
  ins.bind(4, p.info_json);
  ins.bind(5, p.warnings_json);
  ins.bind_blob(6, p.section.data(), p.section.size() * sizeof(double));
  ins.step(im.where);
  Stmt q(im.db, "SELECT id FROM parts WHERE cache_key = ?", im.where);
  q.bind(1, p.cache_key);
  if (!q.step(im.where)) throw InputError(im.where + ": the part record vanished after insertion");
  return q.i64(0);
}

std::optional<PartRecord> ResultsStore::part(std::int64_t id) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT cache_key, name, file, info_json, warnings_json, section FROM parts WHERE id = ?", im.where);
  q.bind(1, id);
  if (!q.step(im.where)) return std::nullopt;
  PartRecord p;
  p.cache_key = q.text(0);
  p.name = q.text(1);
  p.file = q.text(2);
  p.info_json = q.text(3);
  p.warnings_json = q.text(4);
  std::size_t n = 0;
  const void* b = q.blob(5, n);
  p.section.resize(n / sizeof(double));
  if (n) std::memcpy(p.section.data(), b, p.section.size() * sizeof(double));
  return p;
}

namespace {
constexpr const char* kRowColumns =
    "SELECT d_q, theta_q, y_q, check_id, s1, s2, s3, f1, f2, f3, h, q_fc, q_com, q_r, q_v, q_net, v, contacts, finger, "
    "f_req, q_hold FROM poses ";
}  // namespace

namespace {
std::vector<PoseRow> read_rows(Stmt& q, const std::string& where) {
  std::vector<PoseRow> out;
  while (q.step(where)) {
    PoseRow r;
    r.d_q = q.i64(0);
    r.theta_q = q.i64(1);
    r.y_q = q.i64(2);
    r.check = static_cast<Check>(q.i64(3));
    if (!q.is_null(4)) {
      for (int k = 0; k < 3; ++k) {
        r.s[k] = q.f64(4 + k);
        r.face[k] = static_cast<std::uint32_t>(q.i64(7 + k));
      }
      r.h = q.f64(10);
    }
    if (!q.is_null(11)) {
      r.m.q_fc = q.f64(11);
      r.m.q_com = q.f64(12);
      r.m.q_r = q.f64(13);
      r.m.q_v = q.f64(14);
      r.m.q_net = q.f64(15);
      r.m.v = q.f64(16);
    }
    std::size_t n = 0;
    const void* b = q.blob(17, n);
    if (b != nullptr && n == 18 * sizeof(double)) {
      double v[18];
      std::memcpy(v, b, sizeof v);
      for (int k = 0; k < 3; ++k) {
        r.contacts[k].p_O = Vec3(v[6 * k], v[6 * k + 1], v[6 * k + 2]);
        r.contacts[k].n_O = Vec3(v[6 * k + 3], v[6 * k + 4], v[6 * k + 5]);
      }
      r.has_contacts = true;
    }
    if (!q.is_null(18)) r.finger = static_cast<std::uint8_t>(q.i64(18));
    if (!q.is_null(19)) {
      r.m.f_req = q.f64(19);
      r.m.q_hold = q.f64(20);
    }
    out.push_back(r);
  }
  return out;
}
}  // namespace

std::vector<PoseRow> ResultsStore::rows(std::int64_t id) const {
  Impl& im = *impl_;
  Stmt q(im.db, (std::string(kRowColumns) + "WHERE part_id = ?").c_str(), im.where);
  q.bind(1, id);
  return read_rows(q, im.where);
}

std::vector<PoseRow> ResultsStore::rows(std::int64_t id, std::int64_t d_q, std::int64_t lo, std::int64_t hi) const {
  Impl& im = *impl_;
  Stmt q(im.db,
         (std::string(kRowColumns) + "WHERE part_id = ? AND d_q = ? AND theta_q BETWEEN ? AND ? ORDER BY theta_q, y_q")
             .c_str(),
         im.where);
  q.bind(1, id);
  q.bind(2, d_q);
  q.bind(3, lo);
  q.bind(4, hi);
  return read_rows(q, im.where);
}

std::size_t ResultsStore::row_count(std::int64_t id) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT count(*) FROM poses WHERE part_id = ?", im.where);
  q.bind(1, id);
  q.step(im.where);
  return static_cast<std::size_t>(q.i64(0));
}

void ResultsStore::insert(std::int64_t id, const std::vector<PoseRow>& rows) {
  Impl& im = *impl_;
  im.exec("BEGIN IMMEDIATE;");
  try {
    Stmt ins(im.db,
             "INSERT OR IGNORE INTO poses(part_id, d_q, theta_q, y_q, check_id, s1, s2, s3, f1, f2, f3, h, q_fc, "
             "q_com, q_r, q_v, q_net, v, contacts, finger, f_req, q_hold) "
             "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
             im.where);
    for (const PoseRow& r : rows) {
      ins.bind(1, id);
      ins.bind(2, r.d_q);
      ins.bind(3, r.theta_q);
      ins.bind(4, r.y_q);
      ins.bind(5, static_cast<std::int64_t>(r.check));
      if (r.check != Check::no_contact) {  // rows with contacts
        for (int k = 0; k < 3; ++k) {
          ins.bind(6 + k, r.s[k]);
          ins.bind(9 + k, static_cast<std::int64_t>(r.face[k]));
        }
        ins.bind(12, r.h);
      }
      if (r.check == Check::feasible) {
        ins.bind(13, r.m.q_fc);
        ins.bind(14, r.m.q_com);
        ins.bind(15, r.m.q_r);
        ins.bind(16, r.m.q_v);
        ins.bind(17, r.m.q_net);
        ins.bind(18, r.m.v);
      }
      if (r.has_contacts) {
        double v[18];
        for (int k = 0; k < 3; ++k) {
          for (int c = 0; c < 3; ++c) {
            v[6 * k + c] = r.contacts[k].p_O[c];
            v[6 * k + 3 + c] = r.contacts[k].n_O[c];
          }
        }
        ins.bind_blob(19, v, sizeof v);
      }
      if (r.finger != 0) ins.bind(20, static_cast<std::int64_t>(r.finger));
      // The hold check ran (physical, from check hold on): F_req > 0 for a part of positive mass.
      if (r.m.f_req > 0) {
        ins.bind(21, r.m.f_req);
        ins.bind(22, r.m.q_hold);
      }
      ins.step(im.where);
      ins.reset();
    }
    im.exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(im.db, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

std::int64_t ResultsStore::begin_run(const RunRecord& run) {
  Impl& im = *impl_;
  Stmt ins(im.db,
           "INSERT INTO runs(started, version, git_revision, job_path, settings_json, seed, schema_version) "
           "VALUES(?,?,?,?,?,?,?)",
           im.where);
  ins.bind(1, run.started);
  ins.bind(2, run.version);
  ins.bind(3, run.git_revision);
  ins.bind(4, run.job_path);
  ins.bind(5, run.settings_json);
  ins.bind(6, static_cast<std::int64_t>(run.seed));
  ins.bind(7, static_cast<std::int64_t>(run.schema_version));
  ins.step(im.where);
  return sqlite3_last_insert_rowid(im.db);
}

void ResultsStore::add_run_part(std::int64_t run_id, std::int64_t part_id, int position) {
  Impl& im = *impl_;
  Stmt ins(im.db, "INSERT OR REPLACE INTO run_parts(run_id, part_id, position) VALUES(?,?,?)", im.where);
  ins.bind(1, run_id);
  ins.bind(2, part_id);
  ins.bind(3, static_cast<std::int64_t>(position));
  ins.step(im.where);
}

void ResultsStore::finish_run(std::int64_t run_id, const std::string& result_json) {
  Impl& im = *impl_;
  Stmt up(im.db, "UPDATE runs SET finished = ?, result_json = ? WHERE id = ?", im.where);
  up.bind(1, utc_now());
  up.bind(2, result_json);
  up.bind(3, run_id);
  up.step(im.where);
}

std::optional<RunRecord> ResultsStore::run(std::int64_t run_id) const {
  Impl& im = *impl_;
  Stmt q(im.db,
         "SELECT id, started, finished, version, git_revision, job_path, settings_json, seed, schema_version, "
         "result_json FROM runs WHERE id = ?",
         im.where);
  q.bind(1, run_id);
  if (!q.step(im.where)) return std::nullopt;
  RunRecord r;
  r.id = q.i64(0);
  r.started = q.text(1);
  r.finished = q.text(2);
  r.version = q.text(3);
  r.git_revision = q.text(4);
  r.job_path = q.text(5);
  r.settings_json = q.text(6);
  r.seed = static_cast<std::uint64_t>(q.i64(7));
  r.schema_version = static_cast<int>(q.i64(8));
  r.result_json = q.text(9);
  return r;
}

std::optional<std::int64_t> ResultsStore::latest_finished_run() const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT id FROM runs WHERE finished IS NOT NULL ORDER BY id DESC LIMIT 1", im.where);
  if (!q.step(im.where)) return std::nullopt;
  return q.i64(0);
}

std::vector<std::int64_t> ResultsStore::run_parts(std::int64_t run_id) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT part_id FROM run_parts WHERE run_id = ? ORDER BY position", im.where);
  q.bind(1, run_id);
  std::vector<std::int64_t> out;
  while (q.step(im.where)) out.push_back(q.i64(0));
  return out;
}

void ResultsStore::put_attachment(std::int64_t run_id, const std::string& name, const std::string& data) {
  Impl& im = *impl_;
  Stmt ins(im.db, "INSERT OR REPLACE INTO attachments(run_id, name, data) VALUES(?,?,?)", im.where);
  ins.bind(1, run_id);
  ins.bind(2, name);
  ins.bind_blob(3, data.data(), data.size());
  ins.step(im.where);
}

std::optional<std::string> ResultsStore::attachment(std::int64_t run_id, const std::string& name) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT data FROM attachments WHERE run_id = ? AND name = ?", im.where);
  q.bind(1, run_id);
  q.bind(2, name);
  if (!q.step(im.where)) return std::nullopt;
  std::size_t n = 0;
  const void* p = q.blob(0, n);
  return n == 0 ? std::string() : std::string(static_cast<const char*>(p), n);
}

std::vector<std::string> ResultsStore::attachment_names(std::int64_t run_id) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT name FROM attachments WHERE run_id = ? ORDER BY name", im.where);
  q.bind(1, run_id);
  std::vector<std::string> out;
  while (q.step(im.where)) out.push_back(q.text(0));
  return out;
}

bool ResultsStore::integrity_ok() const {
  Impl& im = *impl_;
  Stmt q(im.db, "PRAGMA integrity_check", im.where);
  return q.step(im.where) && q.text(0) == "ok";
}

}  // namespace fingerforge::store
