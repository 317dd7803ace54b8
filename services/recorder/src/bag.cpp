#include "bolter/recorder/bag.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

namespace bolter::recorder {
namespace fs = std::filesystem;

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE bolter_bag (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE metadata (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE files (id INTEGER PRIMARY KEY, role TEXT NOT NULL, path TEXT NOT NULL,
                    content BLOB NOT NULL);
CREATE TABLE types (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, idl TEXT NOT NULL);
CREATE TABLE topics (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE,
                     type_id INTEGER NOT NULL REFERENCES types(id), qos TEXT NOT NULL);
CREATE TABLE writers (id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL REFERENCES topics(id),
                      guid TEXT NOT NULL, UNIQUE(topic_id, guid));
CREATE TABLE samples (id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, writer_id INTEGER NOT NULL,
                      source_ns INTEGER NOT NULL, receive_ns INTEGER NOT NULL,
                      seq INTEGER, tick INTEGER, data BLOB NOT NULL);
-- Kept up to date while recording: built at the end instead, it took over 10 s for a 10-minute
-- full-system run (14 M samples), longer than a launcher waits for a process to stop.
CREATE INDEX samples_by_topic ON samples(topic_id, id);
)sql";

// SQLite keeps uint64 as int64: header values above 2^63 wrap, and wrap back when read.
std::int64_t to_sql(std::uint64_t v) { return static_cast<std::int64_t>(v); }
std::uint64_t from_sql(std::int64_t v) { return static_cast<std::uint64_t>(v); }

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const fs::path& file) : db_(db) {
    if (const int rc = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); rc != SQLITE_OK)
      throw BagError(file.string() + ": " + describe(rc, sqlite3_errmsg(db)));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  // SQLITE_ROW -> true, SQLITE_DONE -> false, anything else throws.
  bool step(const fs::path& file) {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw BagError(file.string() + ": " + describe(rc, sqlite3_errmsg(db_)));
  }
  static std::string describe(int rc, const char* msg) {
    const int primary = rc & 0xff;
    if (primary == SQLITE_CORRUPT)
      return std::string("the file is truncated or corrupt (") + msg + ")";
    if (primary == SQLITE_NOTADB) return std::string("not a bolter recording (") + msg + ")";
    return msg;
  }
  std::string text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    return p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col))) : "";
  }
  std::int64_t int64(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

void bind_text(sqlite3_stmt* s, int i, const std::string& v) {
  sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

}  // namespace

std::string guid_to_hex(std::span<const std::uint8_t> guid) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(guid.size() * 2);
  for (std::uint8_t b : guid) {
    out += kHex[b >> 4];
    out += kHex[b & 0xf];
  }
  return out;
}

// ---------------------------------------------------------------- writer
BagWriter::BagWriter(const fs::path& file, bool overwrite) : file_(file) {
  std::error_code ec;
  if (fs::exists(file, ec)) {
    if (!overwrite)
      throw BagError(file.string() + ": already exists (refusing to overwrite a recording)");
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      fs::remove(fs::path(file.string() + suffix), ec);
  }
  if (sqlite3_open_v2(file.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(file.string() + ": cannot create: " + msg);
  }
  try {
    // WAL: a commit appends to the -wal file and is durable against the process dying;
    // NORMAL skips the fsync per commit (only a power loss can cost the newest commits).
    exec("PRAGMA page_size=16384");
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("PRAGMA foreign_keys=ON");
    exec("BEGIN");
    exec(kSchema);
    Statement s(db_, "INSERT INTO bolter_bag(key, value) VALUES (?, ?)", file_);
    const std::array<std::pair<std::string, std::string>, 3> rows = {{
        {"format", kBagFormat},
        {"version", std::to_string(kBagFormatVersion)},
        {"complete", "0"},
    }};
    for (const auto& [k, v] : rows) {
      bind_text(s.get(), 1, k);
      bind_text(s.get(), 2, v);
      s.step(file_);
      sqlite3_reset(s.get());
    }
    exec("COMMIT");
    if (sqlite3_prepare_v2(db_,
                           "INSERT INTO samples(topic_id, writer_id, source_ns, receive_ns, seq, "
                           "tick, data) VALUES (?, ?, ?, ?, ?, ?, ?)",
                           -1, &insert_sample_, nullptr) != SQLITE_OK ||
        sqlite3_prepare_v2(db_, "INSERT INTO writers(topic_id, guid) VALUES (?, ?)", -1,
                           &insert_writer_, nullptr) != SQLITE_OK)
      throw BagError(file_.string() + ": " + sqlite3_errmsg(db_));
  } catch (...) {
    sqlite3_finalize(insert_sample_);
    sqlite3_finalize(insert_writer_);
    sqlite3_close(db_);
    throw;
  }
}

BagWriter::~BagWriter() {
  if (in_batch_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  sqlite3_finalize(insert_sample_);
  sqlite3_finalize(insert_writer_);
  sqlite3_close(db_);
}

void BagWriter::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw BagError(file_.string() + ": " + msg);
  }
}

void BagWriter::set_metadata(const std::string& key, const std::string& value) {
  Statement s(db_, "INSERT OR REPLACE INTO metadata(key, value) VALUES (?, ?)", file_);
  bind_text(s.get(), 1, key);
  bind_text(s.get(), 2, value);
  s.step(file_);
}

void BagWriter::add_file(const std::string& role, const std::string& path,
                         const std::string& content) {
  Statement s(db_, "INSERT INTO files(role, path, content) VALUES (?, ?, ?)", file_);
  bind_text(s.get(), 1, role);
  bind_text(s.get(), 2, path);
  sqlite3_bind_blob(s.get(), 3, content.data(), static_cast<int>(content.size()), SQLITE_TRANSIENT);
  s.step(file_);
}

std::int64_t BagWriter::add_topic(const std::string& name, const std::string& type_name,
                                  const std::string& idl, const std::string& qos) {
  {
    Statement t(db_, "INSERT OR IGNORE INTO types(name, idl) VALUES (?, ?)", file_);
    bind_text(t.get(), 1, type_name);
    bind_text(t.get(), 2, idl);
    t.step(file_);
  }
  Statement s(db_,
              "INSERT INTO topics(name, type_id, qos) SELECT ?, id, ? FROM types WHERE name = ?",
              file_);
  bind_text(s.get(), 1, name);
  bind_text(s.get(), 2, qos);
  bind_text(s.get(), 3, type_name);
  s.step(file_);
  return sqlite3_last_insert_rowid(db_);
}

std::int64_t BagWriter::add_writer(std::int64_t topic_id, const std::string& guid) {
  sqlite3_reset(insert_writer_);
  sqlite3_bind_int64(insert_writer_, 1, topic_id);
  bind_text(insert_writer_, 2, guid);
  if (sqlite3_step(insert_writer_) != SQLITE_DONE)
    throw BagError(file_.string() + ": " + sqlite3_errmsg(db_));
  return sqlite3_last_insert_rowid(db_);
}

void BagWriter::begin() {
  if (in_batch_) return;
  exec("BEGIN");
  in_batch_ = true;
}

void BagWriter::add_sample(const SampleRow& row) {
  sqlite3_stmt* s = insert_sample_;
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, row.topic_id);
  sqlite3_bind_int64(s, 2, row.writer_id);
  sqlite3_bind_int64(s, 3, row.source_ns);
  sqlite3_bind_int64(s, 4, row.receive_ns);
  if (row.seq)
    sqlite3_bind_int64(s, 5, to_sql(*row.seq));
  else
    sqlite3_bind_null(s, 5);
  if (row.tick)
    sqlite3_bind_int64(s, 6, to_sql(*row.tick));
  else
    sqlite3_bind_null(s, 6);
  // SQLITE_STATIC: the bytes outlive the step (the caller's batch buffer).
  sqlite3_bind_blob(s, 7, row.data.data(), static_cast<int>(row.data.size()), SQLITE_STATIC);
  if (sqlite3_step(s) != SQLITE_DONE) throw BagError(file_.string() + ": " + sqlite3_errmsg(db_));
}

void BagWriter::commit() {
  if (!in_batch_) return;
  in_batch_ = false;
  exec("COMMIT");
}

void BagWriter::rollback() noexcept {
  if (!in_batch_) return;
  in_batch_ = false;
  sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);  // may have rolled back itself
}

void BagWriter::finish() {
  if (finished_) return;
  commit();
  exec("UPDATE bolter_bag SET value = '1' WHERE key = 'complete'");
  exec("PRAGMA wal_checkpoint(TRUNCATE)");
  exec("PRAGMA journal_mode=DELETE");  // one self-contained file from now on
  finished_ = true;
}

// ---------------------------------------------------------------- reader
BagReader::BagReader(const fs::path& file) : file_(file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw BagError(file.string() + ": no such file");
  if (fs::is_directory(file, ec))
    throw BagError(file.string() + ": is a directory, not a recording");
  const auto size = fs::file_size(file, ec);
  if (size == 0) throw BagError(file.string() + ": empty file (0 bytes), not a bolter recording");
  {
    std::ifstream in(file, std::ios::binary);
    std::array<char, 16> magic{};
    in.read(magic.data(), magic.size());
    if (std::string(magic.data(), 15) != "SQLite format 3")
      throw BagError(
          file.string() +
          ": not a bolter recording (not an SQLite database, no MCAP magic at offset 0)");
  }
  // Without a -wal file beside it (a finished recording, or any file from elsewhere) the file is
  // opened immutable: SQLite then creates no -shm or -wal file next to it and rolls back no
  // journal, whatever its header says, so reading leaves the directory and the file as they
  // were. A killed recorder's -wal holds committed batches: then SQLite reads it as usual.
  const bool has_wal = fs::exists(file.string() + "-wal", ec);
  std::string uri = "file:";
  for (const unsigned char c : fs::absolute(file).string()) {
    if (std::isalnum(c) || std::strchr("/._-~", c))
      uri += static_cast<char>(c);
    else
      uri += fmt::format("%{:02X}", c);
  }
  uri += has_wal ? "?mode=ro" : "?mode=ro&immutable=1";
  if (sqlite3_open_v2(uri.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(file.string() + ": cannot open: " + msg);
  }
  try {
    {
      Statement s(db_,
                  "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'bolter_bag'",
                  file_);
      s.step(file_);
      if (s.int64(0) == 0)
        throw BagError(file.string() +
                       ": not a bolter recording (an SQLite database without a bolter_bag table)");
    }
    const auto info = format_info();
    const auto fmt_it = info.find("format");
    if (fmt_it == info.end() || fmt_it->second != kBagFormat)
      throw BagError(file.string() + ": not a bolter recording (format '" +
                     (fmt_it == info.end() ? std::string() : fmt_it->second) + "')");
    const auto ver_it = info.find("version");
    const int version = ver_it == info.end() ? 0 : std::atoi(ver_it->second.c_str());
    if (version < 1 || version > kBagFormatVersion)
      throw BagError(file.string() + ": recording format version " +
                     (ver_it == info.end() ? "?" : ver_it->second) + " is not supported (this " +
                     "build reads version " + std::to_string(kBagFormatVersion) + ")");
    // A truncated file keeps its header but loses pages: SQLite notices on reading them.
    Statement check(db_, "PRAGMA quick_check", file_);
    check.step(file_);
    if (check.text(0) != "ok")
      throw BagError(file.string() + ": the file is truncated or corrupt (" + check.text(0) + ")");
    Statement t(db_,
                "SELECT topics.id, topics.name, types.name, topics.qos, types.idl FROM topics "
                "JOIN types ON types.id = topics.type_id ORDER BY topics.id",
                file_);
    while (t.step(file_))
      topics_.push_back({t.int64(0), t.text(1), t.text(2), t.text(3), t.text(4)});
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

BagReader::~BagReader() { sqlite3_close(db_); }

std::map<std::string, std::string> BagReader::format_info() const {
  std::map<std::string, std::string> out;
  Statement s(db_, "SELECT key, value FROM bolter_bag", file_);
  while (s.step(file_)) out[s.text(0)] = s.text(1);
  return out;
}

bool BagReader::complete() const {
  const auto info = format_info();
  const auto it = info.find("complete");
  return it != info.end() && it->second == "1";
}

std::map<std::string, std::string> BagReader::metadata() const {
  std::map<std::string, std::string> out;
  Statement s(db_, "SELECT key, value FROM metadata", file_);
  while (s.step(file_)) out[s.text(0)] = s.text(1);
  return out;
}

std::vector<FileRow> BagReader::files() const {
  std::vector<FileRow> out;
  Statement s(db_, "SELECT role, path, content FROM files ORDER BY id", file_);
  while (s.step(file_)) {
    const auto* p = static_cast<const char*>(sqlite3_column_blob(s.get(), 2));
    out.push_back({s.text(0), s.text(1),
                   p ? std::string(p, static_cast<size_t>(sqlite3_column_bytes(s.get(), 2))) : ""});
  }
  return out;
}

std::vector<TopicRow> BagReader::topics() const { return topics_; }

const TopicRow* BagReader::find_topic(const std::string& name) const {
  for (const auto& t : topics_)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<WriterRow> BagReader::writers() const {
  std::vector<WriterRow> out;
  Statement s(db_, "SELECT id, topic_id, guid FROM writers ORDER BY id", file_);
  while (s.step(file_)) out.push_back({s.int64(0), s.int64(1), s.text(2)});
  return out;
}

std::int64_t BagReader::sample_count() const {
  Statement s(db_, "SELECT count(*) FROM samples", file_);
  s.step(file_);
  return s.int64(0);
}

void BagReader::for_each_sample(const SampleFilter& filter,
                                const std::function<bool(const SampleView&)>& f) const {
  std::string sql =
      "SELECT id, topic_id, writer_id, source_ns, receive_ns, seq, tick, data FROM samples";
  std::string where;
  auto add = [&](const std::string& c) { where += (where.empty() ? " WHERE " : " AND ") + c; };
  if (!filter.topic_ids.empty()) {
    std::string ids;
    // Appended piecewise: `(cond ? "" : ",") + std::to_string(id)` trips GCC 12's false
    // -Wrestrict at -O3 (GCC bug 105329).
    for (auto id : filter.topic_ids) {
      if (!ids.empty()) ids += ',';
      ids += std::to_string(id);
    }
    add("topic_id IN (" + ids + ")");
  }
  if (filter.receive_from_ns) add("receive_ns >= " + std::to_string(*filter.receive_from_ns));
  if (filter.receive_to_ns) add("receive_ns <= " + std::to_string(*filter.receive_to_ns));
  sql += where + " ORDER BY id";
  Statement s(db_, sql.c_str(), file_);
  SampleView v;
  while (s.step(file_)) {
    v.id = s.int64(0);
    v.topic_id = s.int64(1);
    v.writer_id = s.int64(2);
    v.source_ns = s.int64(3);
    v.receive_ns = s.int64(4);
    // Receive times are nanoseconds since 1970 and every tool subtracts two of them (spans,
    // export times, play pacing): a negative one could only come from an edited file, and two
    // of opposite sign would overflow. Two non-negative int64 never overflow when subtracted.
    if (v.receive_ns < 0)
      throw BagError(fmt::format("{}: sample {} (row id): receive time {} ns is before 1970",
                                 file_.string(), v.id, v.receive_ns));
    v.seq = sqlite3_column_type(s.get(), 5) == SQLITE_NULL
                ? std::nullopt
                : std::optional<std::uint64_t>(from_sql(s.int64(5)));
    v.tick = sqlite3_column_type(s.get(), 6) == SQLITE_NULL
                 ? std::nullopt
                 : std::optional<std::uint64_t>(from_sql(s.int64(6)));
    const auto* p = static_cast<const std::byte*>(sqlite3_column_blob(s.get(), 7));
    v.data = {p, static_cast<size_t>(sqlite3_column_bytes(s.get(), 7))};
    if (!f(v)) break;
  }
}

}  // namespace bolter::recorder
