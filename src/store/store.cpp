// The SQLite results store.
#include "fingerforge/store/store.hpp"

#include <sqlite3.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <tuple>

#include "fingerforge/core/error.hpp"

namespace fingerforge::store {

GridIndex::GridIndex(const std::vector<double>& theta, const std::vector<double>& y_o) : ny_(y_o.size()) {
  for (std::size_t i = 0; i < theta.size(); ++i) theta_.emplace(quantize6(theta[i]), i);
  for (std::size_t i = 0; i < y_o.size(); ++i) y_.emplace(quantize6(y_o[i]), i);
}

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
CREATE TABLE IF NOT EXISTS pose_blocks(
  part_id INTEGER NOT NULL, design TEXT NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL,
  count INTEGER NOT NULL, data BLOB NOT NULL,
  PRIMARY KEY(part_id, design, d_q, theta_q)) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS epsilons(
  part_id INTEGER NOT NULL, design TEXT NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL,
  y_q INTEGER NOT NULL, cone_edges INTEGER NOT NULL, torque_scale REAL NOT NULL, epsilon REAL NOT NULL,
  PRIMARY KEY(part_id, design, d_q, theta_q, y_q, cone_edges, torque_scale)) WITHOUT ROWID;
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

// Schema 4 → 5 (issue 16) keeps a block per (part, design, θ) instead of a row per pose
// (encode_block below); the rows are converted in C++ (migrate_4_to_5), then the old table
// goes. A store that old is migrated straight to schema 6's blocks (design key '').
const char* kCreateBlocks = R"sql(
CREATE TABLE IF NOT EXISTS pose_blocks(
  part_id INTEGER NOT NULL, design TEXT NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL,
  count INTEGER NOT NULL, data BLOB NOT NULL,
  PRIMARY KEY(part_id, design, d_q, theta_q)) WITHOUT ROWID;
)sql";

// Schema 5 → 6 (issue 17 §1) keys blocks and ε by the design's parameters beyond d_f too (the
// `design` column, store::design_key): every earlier row is of the paper's finger, whose key is
// ''. A primary key cannot be altered in SQLite, so both tables are copied into new ones (a
// version-5 store written before ε was kept has no epsilons table: an empty one stands in).
const char* kMigrate5To6 = R"sql(
CREATE TABLE IF NOT EXISTS epsilons(
  part_id INTEGER NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL, y_q INTEGER NOT NULL,
  cone_edges INTEGER NOT NULL, torque_scale REAL NOT NULL, epsilon REAL NOT NULL,
  PRIMARY KEY(part_id, d_q, theta_q, y_q, cone_edges, torque_scale)) WITHOUT ROWID;
CREATE TABLE pose_blocks_6(
  part_id INTEGER NOT NULL, design TEXT NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL,
  count INTEGER NOT NULL, data BLOB NOT NULL,
  PRIMARY KEY(part_id, design, d_q, theta_q)) WITHOUT ROWID;
INSERT INTO pose_blocks_6(part_id, design, d_q, theta_q, count, data)
  SELECT part_id, '', d_q, theta_q, count, data FROM pose_blocks;
DROP TABLE pose_blocks;
ALTER TABLE pose_blocks_6 RENAME TO pose_blocks;
CREATE TABLE epsilons_6(
  part_id INTEGER NOT NULL, design TEXT NOT NULL, d_q INTEGER NOT NULL, theta_q INTEGER NOT NULL,
  y_q INTEGER NOT NULL, cone_edges INTEGER NOT NULL, torque_scale REAL NOT NULL, epsilon REAL NOT NULL,
  PRIMARY KEY(part_id, design, d_q, theta_q, y_q, cone_edges, torque_scale)) WITHOUT ROWID;
INSERT INTO epsilons_6(part_id, design, d_q, theta_q, y_q, cone_edges, torque_scale, epsilon)
  SELECT part_id, '', d_q, theta_q, y_q, cone_edges, torque_scale, epsilon FROM epsilons;
DROP TABLE epsilons;
ALTER TABLE epsilons_6 RENAME TO epsilons;
UPDATE meta SET value='6' WHERE key='schema_version';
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

// Below, with the pose blocks.
void migrate_4_to_5(sqlite3* db, const std::string& where);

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
    q.reset();
    Stmt any(im.db, "SELECT count(*) FROM sqlite_master", im.where);
    any.step(im.where);
    const bool empty = any.i64(0) == 0;
    any.reset();  // no statement may hold sqlite_master while a migration drops a table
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
      v.reset();
      if (found >= 1 && found <= 4) {
        if (found == 1) im.exec(kMigrate1To2);
        if (found <= 2) im.exec(kMigrate2To3);
        if (found <= 3) im.exec(kMigrate3To4);
        im.exec(kCreateBlocks);
        migrate_4_to_5(im.db, im.where);
        im.exec("DROP TABLE poses; UPDATE meta SET value='6' WHERE key='schema_version';");
        s->migrated_from_ = found;
        found = kSchemaVersion;
      } else if (found == 5) {
        im.exec(kMigrate5To6);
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

// ---- Pose blocks (schema 5, issue 16) ----
//
// One block per (part, d_q, θ_q): the poses of that θ in y_q order. A rejected pose keeps only
// its check (all that a run, a report or a validation reads back of it: the outcome table
// keeps a byte for it); a feasible pose, and one the hold check rejected, keep their whole
// outcome and contacts, bit for bit. Layout before compression (little-endian):
//   varint count; count zigzag varints: y_q − previous y_q (the first from 0); count check bytes;
//   per rich pose, in order: s[3] f64, face[3] u32, h f64, finger u8, q_fc q_com q_r q_v q_net v
//   f_req q_hold f64, has_contacts u8, then 18 f64 (p_O, n_O of each contact) when it has them.
// Stored as: format byte 1, varint raw size, zlib stream of the raw bytes.
// 1: the schema-5 block; 2: the same with each kept row's solved θ (grasp_space.theta_solve,
// issue 17 §2), written only when a kept row of the block has one, so blocks without stay 1;
// 3: format 2 with four contacts per kept row (s, faces and contacts of finger 1's two tips and
// finger 2's two: a 2 + 2 finger, issue 17 §1), written for such designs only.
constexpr unsigned char kBlockFormat = 1;
constexpr unsigned char kBlockFormatSolved = 2;
constexpr unsigned char kBlockFormatFour = 3;

void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out += static_cast<char>((v & 0x7f) | 0x80);
    v >>= 7;
  }
  out += static_cast<char>(v);
}
template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

class Reader {
 public:
  Reader(const unsigned char* p, std::size_t n, const std::string& where) : begin_(p), p_(p), end_(p + n), where_(where) {}
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      need(1);
      const unsigned char c = *p_++;
      v |= static_cast<std::uint64_t>(c & 0x7f) << shift;
      if (!(c & 0x80)) return v;
    }
    bad();
  }
  template <class T>
  T get() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
    return v;
  }
  [[nodiscard]] bool done() const { return p_ == end_; }
  [[nodiscard]] std::size_t consumed() const { return static_cast<std::size_t>(p_ - begin_); }
  [[noreturn]] void bad() const { throw InputError(where_ + ": a stored pose block is damaged"); }

 private:
  void need(std::size_t n) const {
    if (static_cast<std::size_t>(end_ - p_) < n) bad();
  }
  const unsigned char* begin_;
  const unsigned char* p_;
  const unsigned char* end_;
  const std::string& where_;
};

std::uint64_t zigzag(std::int64_t v) { return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63); }
std::int64_t unzigzag(std::uint64_t v) { return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1); }

// `rows`: one (d_q, θ_q), sorted by y_q, no y_q twice.
std::string encode_block(const std::vector<const PoseRow*>& rows) {
  const bool four = std::any_of(rows.begin(), rows.end(),
                                [](const PoseRow* r) { return keeps_outcome(r->check) && r->n_contacts == 4; });
  const bool solved = four || std::any_of(rows.begin(), rows.end(), [](const PoseRow* r) {
                        return keeps_outcome(r->check) && r->solved_theta;
                      });
  const int nc = four ? 4 : 3;
  std::string raw;
  raw.reserve(rows.size() * 3);
  put_varint(raw, rows.size());
  std::int64_t prev = 0;
  for (const PoseRow* r : rows) {
    put_varint(raw, zigzag(r->y_q - prev));
    prev = r->y_q;
  }
  for (const PoseRow* r : rows) raw += static_cast<char>(r->check);
  for (const PoseRow* r : rows) {
    if (!keeps_outcome(r->check)) continue;
    for (int i = 0; i < nc; ++i) put(raw, r->s[static_cast<std::size_t>(i)]);
    for (int i = 0; i < nc; ++i) put(raw, r->face[static_cast<std::size_t>(i)]);
    put(raw, r->h);
    put(raw, r->finger);
    for (const double v : {r->m.q_fc, r->m.q_com, r->m.q_r, r->m.q_v, r->m.q_net, r->m.v, r->m.f_req, r->m.q_hold}) {
      put(raw, v);
    }
    put(raw, static_cast<std::uint8_t>(r->has_contacts ? 1 : 0));
    if (r->has_contacts) {
      for (int i = 0; i < nc; ++i) {
        const Contact& c = r->contacts[static_cast<std::size_t>(i)];
        for (int k = 0; k < 3; ++k) put(raw, c.p_O[k]);
        for (int k = 0; k < 3; ++k) put(raw, c.n_O[k]);
      }
    }
    if (solved) {
      put(raw, static_cast<std::uint8_t>(r->solved_theta ? 1 : 0));
      if (r->solved_theta) put(raw, *r->solved_theta);
    }
  }
  std::string out;
  out += static_cast<char>(four ? kBlockFormatFour : solved ? kBlockFormatSolved : kBlockFormat);
  put_varint(out, raw.size());
  uLongf n = compressBound(static_cast<uLong>(raw.size()));
  const std::size_t head = out.size();
  out.resize(head + n);
  if (compress2(reinterpret_cast<Bytef*>(out.data() + head), &n, reinterpret_cast<const Bytef*>(raw.data()),
                static_cast<uLong>(raw.size()), 1) != Z_OK) {
    throw InputError("the results store: zlib could not compress a pose block");
  }
  out.resize(head + n);
  return out;
}

// A stored block decoded: every pose's y_q and check, the rich poses' rows in full.
void decode_block(const void* data, std::size_t size, const std::string& design, std::int64_t d_q,
                  std::int64_t theta_q, const std::string& where, PoseBlock& out) {
  out.design = design;
  out.d_q = d_q;
  out.theta_q = theta_q;
  out.y_q.clear();
  out.check.clear();
  out.rich.clear();
  Reader head(static_cast<const unsigned char*>(data), size, where);
  const auto format = head.get<std::uint8_t>();
  if (format != kBlockFormat && format != kBlockFormatSolved && format != kBlockFormatFour) head.bad();
  const int nc = format == kBlockFormatFour ? 4 : 3;
  const std::uint64_t raw_size = head.varint();
  const std::size_t used = head.consumed();
  if (raw_size > (std::uint64_t{1} << 32)) head.bad();
  std::string raw(raw_size, '\0');
  uLongf n = static_cast<uLongf>(raw_size);
  if (uncompress(reinterpret_cast<Bytef*>(raw.data()), &n, static_cast<const Bytef*>(data) + used,
                 static_cast<uLong>(size - used)) != Z_OK ||
      n != raw_size) {
    head.bad();
  }
  Reader in(reinterpret_cast<const unsigned char*>(raw.data()), raw.size(), where);
  const std::uint64_t count = in.varint();
  if (count > raw.size()) in.bad();
  out.y_q.resize(count);
  out.check.resize(count);
  std::int64_t y = 0;
  for (std::size_t i = 0; i < count; ++i) {
    y += unzigzag(in.varint());
    out.y_q[i] = y;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const auto c = in.get<std::uint8_t>();
    if (c >= kNumChecks) in.bad();
    out.check[i] = static_cast<Check>(c);
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!keeps_outcome(out.check[i])) continue;
    PoseRow& r = out.rich.emplace_back();
    r.design = design;
    r.d_q = d_q;
    r.theta_q = theta_q;
    r.y_q = out.y_q[i];
    r.check = out.check[i];
    r.n_contacts = static_cast<std::uint8_t>(nc);
    for (int k = 0; k < nc; ++k) r.s[static_cast<std::size_t>(k)] = in.get<double>();
    for (int k = 0; k < nc; ++k) r.face[static_cast<std::size_t>(k)] = in.get<std::uint32_t>();
    r.h = in.get<double>();
    r.finger = in.get<std::uint8_t>();
    for (double* v : {&r.m.q_fc, &r.m.q_com, &r.m.q_r, &r.m.q_v, &r.m.q_net, &r.m.v, &r.m.f_req, &r.m.q_hold}) {
      *v = in.get<double>();
    }
    r.has_contacts = in.get<std::uint8_t>() != 0;
    if (r.has_contacts) {
      for (int i = 0; i < nc; ++i) {
        Contact& c = r.contacts[static_cast<std::size_t>(i)];
        for (int k = 0; k < 3; ++k) c.p_O[k] = in.get<double>();
        for (int k = 0; k < 3; ++k) c.n_O[k] = in.get<double>();
      }
    }
    if (format != kBlockFormat && in.get<std::uint8_t>() != 0) r.solved_theta = in.get<double>();
  }
  if (!in.done()) in.bad();
}

// The block's poses as rows, appended to `out`.
void append_rows(const PoseBlock& b, std::vector<PoseRow>& out) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < b.y_q.size(); ++i) {
    if (keeps_outcome(b.check[i])) {
      out.push_back(b.rich[k++]);
      continue;
    }
    PoseRow& r = out.emplace_back();
    r.design = b.design;
    r.d_q = b.d_q;
    r.theta_q = b.theta_q;
    r.y_q = b.y_q[i];
    r.check = b.check[i];
  }
}

std::vector<PoseRow> read_blocks(Stmt& q, const std::string& where) {
  std::vector<PoseRow> out;
  PoseBlock b;
  while (q.step(where)) {
    std::size_t n = 0;
    const void* data = q.blob(3, n);
    decode_block(data, n, q.text(0), q.i64(1), q.i64(2), where, b);
    append_rows(b, out);
  }
  return out;
}

// Writes `order`'s rows (any order; the first of equal keys counts) into pose_blocks, inside
// the caller's transaction. A block already stored keeps its poses and gains the new y_q.
void write_blocks(sqlite3* db, std::int64_t id, std::vector<const PoseRow*> order, const std::string& where) {
  std::stable_sort(order.begin(), order.end(), [](const PoseRow* a, const PoseRow* b) {
    return std::tie(a->design, a->d_q, a->theta_q, a->y_q) < std::tie(b->design, b->d_q, b->theta_q, b->y_q);
  });
  Stmt ins(db,
           "INSERT INTO pose_blocks(part_id, design, d_q, theta_q, count, data) VALUES(?,?,?,?,?,?) "
           "ON CONFLICT DO NOTHING",
           where);
  Stmt get(db,
           "SELECT design, d_q, theta_q, data FROM pose_blocks WHERE part_id = ? AND design = ? AND d_q = ? AND "
           "theta_q = ?",
           where);
  Stmt upd(db,
           "UPDATE pose_blocks SET count = ?, data = ? WHERE part_id = ? AND design = ? AND d_q = ? AND theta_q = ?",
           where);
  std::vector<const PoseRow*> block;
  for (std::size_t i = 0; i < order.size();) {
    const std::string& design = order[i]->design;
    const std::int64_t d_q = order[i]->d_q, theta_q = order[i]->theta_q;
    block.clear();
    for (; i < order.size() && order[i]->design == design && order[i]->d_q == d_q && order[i]->theta_q == theta_q;
         ++i) {
      if (block.empty() || block.back()->y_q != order[i]->y_q) block.push_back(order[i]);
    }
    const std::string data = encode_block(block);
    ins.bind(1, id);
    ins.bind(2, design);
    ins.bind(3, d_q);
    ins.bind(4, theta_q);
    ins.bind(5, static_cast<std::int64_t>(block.size()));
    ins.bind_blob(6, data.data(), data.size());
    ins.step(where);
    ins.reset();
    if (sqlite3_changes(db) != 0) continue;
    // Merge with the stored block: its poses are kept (they are equal), the new ones added.
    get.bind(1, id);
    get.bind(2, design);
    get.bind(3, d_q);
    get.bind(4, theta_q);
    std::vector<PoseRow> stored = read_blocks(get, where);
    get.reset();
    std::vector<const PoseRow*> merged;
    std::size_t a = 0, b = 0;
    while (a < stored.size() || b < block.size()) {
      if (b == block.size() || (a < stored.size() && stored[a].y_q <= block[b]->y_q)) {
        if (b < block.size() && stored[a].y_q == block[b]->y_q) ++b;
        merged.push_back(&stored[a++]);
      } else {
        merged.push_back(block[b++]);
      }
    }
    if (merged.size() == stored.size()) continue;
    const std::string m = encode_block(merged);
    upd.bind(1, static_cast<std::int64_t>(merged.size()));
    upd.bind_blob(2, m.data(), m.size());
    upd.bind(3, id);
    upd.bind(4, design);
    upd.bind(5, d_q);
    upd.bind(6, theta_q);
    upd.step(where);
    upd.reset();
  }
}

// Schema ≤ 4's poses table, a row per pose, into blocks (inside the open transaction).
void migrate_4_to_5(sqlite3* db, const std::string& where) {
  Stmt q(db,
         "SELECT part_id, d_q, theta_q, y_q, check_id, s1, s2, s3, f1, f2, f3, h, q_fc, q_com, q_r, q_v, q_net, v, "
         "contacts, finger, f_req, q_hold FROM poses ORDER BY part_id, d_q, theta_q, y_q",
         where);
  std::vector<PoseRow> rows;
  std::int64_t part = 0;
  const auto flush = [&] {
    std::vector<const PoseRow*> order;
    for (const PoseRow& r : rows) order.push_back(&r);
    if (!order.empty()) write_blocks(db, part, std::move(order), where);
    rows.clear();
  };
  while (q.step(where)) {
    if (q.i64(0) != part || rows.size() >= 65536) {
      flush();
      part = q.i64(0);
    }
    PoseRow r;
    r.d_q = q.i64(1);
    r.theta_q = q.i64(2);
    r.y_q = q.i64(3);
    r.check = static_cast<Check>(q.i64(4));
    if (!q.is_null(5)) {
      for (int k = 0; k < 3; ++k) {
        r.s[k] = q.f64(5 + k);
        r.face[k] = static_cast<std::uint32_t>(q.i64(8 + k));
      }
      r.h = q.f64(11);
    }
    if (!q.is_null(12)) {
      r.m.q_fc = q.f64(12);
      r.m.q_com = q.f64(13);
      r.m.q_r = q.f64(14);
      r.m.q_v = q.f64(15);
      r.m.q_net = q.f64(16);
      r.m.v = q.f64(17);
    }
    std::size_t n = 0;
    const void* b = q.blob(18, n);
    if (b != nullptr && n == 18 * sizeof(double)) {
      double v[18];
      std::memcpy(v, b, sizeof v);
      for (int k = 0; k < 3; ++k) {
        r.contacts[k].p_O = Vec3(v[6 * k], v[6 * k + 1], v[6 * k + 2]);
        r.contacts[k].n_O = Vec3(v[6 * k + 3], v[6 * k + 4], v[6 * k + 5]);
      }
      r.has_contacts = true;
    }
    if (!q.is_null(19)) r.finger = static_cast<std::uint8_t>(q.i64(19));
    if (!q.is_null(20)) {
      r.m.f_req = q.f64(20);
      r.m.q_hold = q.f64(21);
    }
    rows.push_back(r);
  }
  flush();
}

}  // namespace

std::vector<PoseRow> ResultsStore::rows(std::int64_t id) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT design, d_q, theta_q, data FROM pose_blocks WHERE part_id = ? ORDER BY design, d_q, theta_q",
         im.where);
  q.bind(1, id);
  return read_blocks(q, im.where);
}

std::vector<PoseRow> ResultsStore::rows(std::int64_t id, std::int64_t d_q, std::int64_t lo, std::int64_t hi) const {
  return rows(id, std::string(), d_q, lo, hi);
}

std::vector<PoseRow> ResultsStore::rows(std::int64_t id, const std::string& design, std::int64_t d_q, std::int64_t lo,
                                        std::int64_t hi) const {
  std::vector<PoseRow> out;
  for (const PoseBlock& b : blocks(id, design, d_q, lo, hi)) append_rows(b, out);
  return out;
}

std::vector<PoseBlock> ResultsStore::blocks(std::int64_t id, std::int64_t d_q, std::int64_t lo, std::int64_t hi) const {
  return blocks(id, std::string(), d_q, lo, hi);
}

std::vector<PoseBlock> ResultsStore::blocks(std::int64_t id, const std::string& design, std::int64_t d_q,
                                            std::int64_t lo, std::int64_t hi) const {
  Impl& im = *impl_;
  Stmt q(im.db,
         "SELECT design, d_q, theta_q, data FROM pose_blocks WHERE part_id = ? AND design = ? AND d_q = ? AND "
         "theta_q BETWEEN ? AND ? ORDER BY theta_q",
         im.where);
  q.bind(1, id);
  q.bind(2, design);
  q.bind(3, d_q);
  q.bind(4, lo);
  q.bind(5, hi);
  std::vector<PoseBlock> out;
  while (q.step(im.where)) {
    std::size_t n = 0;
    const void* data = q.blob(3, n);
    decode_block(data, n, q.text(0), q.i64(1), q.i64(2), im.where, out.emplace_back());
  }
  return out;
}

std::vector<StoredEpsilon> ResultsStore::epsilons(std::int64_t id, int cone_edges, double torque_scale) const {
  Impl& im = *impl_;
  Stmt q(im.db,
         "SELECT d_q, theta_q, y_q, epsilon, design FROM epsilons WHERE part_id = ? AND cone_edges = ? AND "
         "torque_scale = ?",
         im.where);
  q.bind(1, id);
  q.bind(2, static_cast<std::int64_t>(cone_edges));
  q.bind(3, torque_scale);
  std::vector<StoredEpsilon> out;
  while (q.step(im.where)) out.push_back({q.i64(0), q.i64(1), q.i64(2), q.f64(3), q.text(4)});
  return out;
}

void ResultsStore::put_epsilons(std::int64_t id, int cone_edges, double torque_scale,
                                const std::vector<StoredEpsilon>& values) {
  if (values.empty()) return;
  Impl& im = *impl_;
  im.exec("BEGIN IMMEDIATE;");
  try {
    Stmt ins(im.db,
             "INSERT OR IGNORE INTO epsilons(part_id, d_q, theta_q, y_q, cone_edges, torque_scale, epsilon, design) "
             "VALUES(?,?,?,?,?,?,?,?)",
             im.where);
    for (const StoredEpsilon& e : values) {
      ins.bind(1, id);
      ins.bind(2, e.d_q);
      ins.bind(3, e.theta_q);
      ins.bind(4, e.y_q);
      ins.bind(5, static_cast<std::int64_t>(cone_edges));
      ins.bind(6, torque_scale);
      ins.bind(7, e.epsilon);
      ins.bind(8, e.design);
      ins.step(im.where);
      ins.reset();
    }
    im.exec("COMMIT;");
  } catch (...) {
    sqlite3_exec(im.db, "ROLLBACK;", nullptr, nullptr, nullptr);
    throw;
  }
}

std::size_t ResultsStore::row_count(std::int64_t id) const {
  Impl& im = *impl_;
  Stmt q(im.db, "SELECT coalesce(sum(count), 0) FROM pose_blocks WHERE part_id = ?", im.where);
  q.bind(1, id);
  q.step(im.where);
  return static_cast<std::size_t>(q.i64(0));
}

void ResultsStore::insert(std::int64_t id, const std::vector<PoseRow>& rows) {
  std::vector<const PoseRow*> order;
  order.reserve(rows.size());
  for (const PoseRow& r : rows) order.push_back(&r);
  insert(id, std::move(order));
}

void ResultsStore::insert(std::int64_t id, std::vector<const PoseRow*> rows) {
  Impl& im = *impl_;
  im.exec("BEGIN IMMEDIATE;");
  try {
    write_blocks(im.db, id, std::move(rows), im.where);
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

void ResultsStore::remove_attachment(std::int64_t run_id, const std::string& name) {
  Impl& im = *impl_;
  Stmt del(im.db, "DELETE FROM attachments WHERE run_id = ? AND name = ?", im.where);
  del.bind(1, run_id);
  del.bind(2, name);
  del.step(im.where);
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
