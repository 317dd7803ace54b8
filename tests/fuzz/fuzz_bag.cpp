// A whole recording through the bag tools: `info` (analyze, format_info), `export` (every topic)
// and `check`'s planning step (plan_check: everything before a file is written or a process
// started). Input: byte 0 = E, then E row edits, then the SQLite file. libFuzzer mutates the
// file's pages; the edits rewrite single values of its rows (metadata, stored files, topics,
// writers, samples), which page mutations rarely reach past SQLite's own checks.
//   edit: table (1 byte), row (1 byte, the n-th by rowid), column (1 byte), length (2 bytes
//   little endian), value (length bytes; integer columns take the first 8 as int64 LE)
// Bad input: BagError or ConfigError with a message; plan_check must not create its directory.
#include <sqlite3.h>
#include <unistd.h>
#include <yaml-cpp/exceptions.h>
#include <bolter/bag/bag_tools.hpp>
#include <bolter/config/params.hpp>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"

namespace fs = std::filesystem;
namespace bb = bolter::bag;
namespace br = bolter::recorder;

namespace {

constexpr std::string_view kTarget = "bag";

struct Column {
  const char* name;
  bool integer;
};
struct Table {
  const char* name;
  std::vector<Column> columns;
};
const std::vector<Table>& tables() {
  static const std::vector<Table> t = {
      {"files", {{"content", false}, {"path", false}, {"role", false}}},
      {"metadata", {{"value", false}, {"key", false}}},
      {"samples",
       {{"data", false},
        {"tick", true},
        {"seq", true},
        {"topic_id", true},
        {"writer_id", true},
        {"receive_ns", true}}},
      {"topics", {{"name", false}, {"type_id", true}, {"qos", false}}},
      {"types", {{"name", false}, {"idl", false}}},
      {"writers", {{"guid", false}, {"topic_id", true}}},
      {"bolter_bag", {{"value", false}}},
  };
  return t;
}

// Applies the edits to the file; false when they are malformed (nothing to test then).
bool apply_edits(const fs::path& file, const std::uint8_t*& data, std::size_t& size) {
  if (size < 1) return false;
  std::size_t edits = data[0];
  ++data, --size;
  if (edits == 0) return true;
  sqlite3* db = nullptr;
  struct Close {
    sqlite3*& db;
    ~Close() { sqlite3_close(db); }
  } close{db};
  // Only the edits' own statements write: a file whose pages are already broken fails here.
  const bool opened = sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == 0;
  for (; edits > 0; --edits) {
    if (size < 5) return false;
    const auto& table = tables()[data[0] % tables().size()];
    const auto& column = table.columns[data[2] % table.columns.size()];
    const int row = data[1];
    std::size_t len = data[3] | (std::size_t{data[4]} << 8);
    data += 5, size -= 5;
    if (len > size) len = size;
    const std::string sql = std::string("UPDATE ") + table.name + " SET " + column.name +
                            " = ? WHERE rowid = (SELECT rowid FROM " + table.name +
                            " ORDER BY rowid LIMIT 1 OFFSET " + std::to_string(row) + ")";
    sqlite3_stmt* st = nullptr;
    if (opened && sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK) {
      if (column.integer) {
        std::int64_t v = 0;
        std::memcpy(&v, data, std::min<std::size_t>(len, 8));
        sqlite3_bind_int64(st, 1, v);
      } else {
        sqlite3_bind_blob(st, 1, data, static_cast<int>(len), SQLITE_TRANSIENT);
      }
      sqlite3_step(st);
    }
    sqlite3_finalize(st);
    data += len, size -= len;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir =
      fs::temp_directory_path() / ("bolter-fuzz-bag-" + std::to_string(::getpid()));
  static const bool made = [] {
    std::atexit([] {  // not dir: that static is destroyed first
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("bolter-fuzz-bag-" + std::to_string(::getpid())),
                     ec);
    });
    return fs::create_directories(dir) || fs::is_directory(dir);
  }();
  if (!made) bolter::fuzz::fail(kTarget, "cannot create " + dir.string());
  const auto file = dir / "input.bag";
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(file.string() + suffix);
  const auto* header = data;
  std::size_t header_size = size;
  // Skip the edits to find the file's bytes, write them, then apply the edits to the file.
  {
    const std::uint8_t* p = data;
    std::size_t n = size;
    if (n < 1) return 0;
    std::size_t edits = p[0];
    ++p, --n;
    for (; edits > 0; --edits) {
      if (n < 5) return 0;
      std::size_t len = p[3] | (std::size_t{p[4]} << 8);
      p += 5, n -= 5;
      len = std::min(len, n);
      p += len, n -= len;
    }
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
  }
  if (!apply_edits(file, header, header_size)) return 0;
  const auto work = dir / "work";
  try {
    const br::BagReader bag(file);
    (void)bb::format_info(bag, br::analyze(bag));
    for (const auto& t : bag.topics()) {
      std::ostringstream csv;
      try {
        (void)bb::export_csv(bag, t.name, csv);
      } catch (const br::BagError& e) {
        bolter::fuzz::expect_message(kTarget, e);
      }
    }
    bb::CheckInputs in;
    in.work = work;
    (void)bb::plan_check(bag, in);
  } catch (const br::BagError& e) {
    bolter::fuzz::expect_message(kTarget, e);
  } catch (const bolter::config::ConfigError& e) {
    bolter::fuzz::expect_message(kTarget, e);
  } catch (const YAML::Exception& e) {
    bolter::fuzz::fail(kTarget, std::string("a raw yaml-cpp error escaped: ") + e.what());
  }
  if (fs::exists(work)) bolter::fuzz::fail(kTarget, "plan_check wrote its work directory");
  return 0;
}
