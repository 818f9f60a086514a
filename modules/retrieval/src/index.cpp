#include "reeb/retrieval/index.h"

#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>

#include "reeb/mesh/errors.h"

namespace fs = std::filesystem;

namespace reeb::retrieval {

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t state) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    state ^= p[i];
    state *= 1099511628211ULL;
  }
  return state;
}

std::string content_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInputError(path + ": cannot open for reading");
  std::uint64_t h = 14695981039346656037ULL;
  std::vector<char> buf(1 << 16);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h = fnv1a64(buf.data(), static_cast<std::size_t>(in.gcount()), h);
  }
  if (in.bad()) throw InvalidInputError(path + ": read error");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

namespace {

// RAII prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void bind(int i, const std::string& s) {
    check(sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
  }
  void bind(int i, std::int64_t v) { check(sqlite3_bind_int64(stmt_, i, v)); }
  void bind(int i, double v) { check(sqlite3_bind_double(stmt_, i, v)); }
  void bind_blob(int i, const std::vector<std::uint8_t>& b) {
    check(sqlite3_bind_blob(stmt_, i, b.empty() ? "" : static_cast<const void*>(b.data()),
                            static_cast<int>(b.size()), SQLITE_TRANSIENT));
  }
  /// true when a row is available.
  bool step() {
    int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
    return false;
  }
  std::string text(int c) const {
    auto* p = sqlite3_column_text(stmt_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, c)))
             : std::string();
  }
  std::int64_t integer(int c) const { return sqlite3_column_int64(stmt_, c); }
  double real(int c) const { return sqlite3_column_double(stmt_, c); }
  std::vector<std::uint8_t> blob(int c) const {
    const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, c));
    int n = sqlite3_column_bytes(stmt_, c);
    return p ? std::vector<std::uint8_t>(p, p + n) : std::vector<std::uint8_t>();
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail("bind");
  }
  [[noreturn]] void fail(const char* what) {
    throw InvalidInputError(path_ + ": index database error (" + what + "): " + sqlite3_errmsg(db_));
  }
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* stmt_ = nullptr;
};

void exec(sqlite3* db, const std::string& path, const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    std::string m = msg ? msg : sqlite3_errmsg(db);
    sqlite3_free(msg);
    throw InvalidInputError(path + ": index database error: " + m);
  }
}

std::int64_t pragma_int(sqlite3* db, const std::string& path, const char* sql) {
  Statement st(db, path, sql);
  return st.step() ? st.integer(0) : 0;
}

const char* kSchema =
    "CREATE TABLE shapes ("
    "  id INTEGER PRIMARY KEY,"
    "  path TEXT NOT NULL UNIQUE,"
    "  hash TEXT NOT NULL,"
    "  file_size INTEGER NOT NULL,"
    "  status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),"
    "  error TEXT NOT NULL DEFAULT '',"
    "  format_version INTEGER NOT NULL,"
    "  signature BLOB NOT NULL,"
    "  seconds REAL NOT NULL DEFAULT 0,"
    "  indexed_at TEXT NOT NULL DEFAULT (datetime('now')));";

IndexEntry read_entry(const Statement& st, bool with_signature) {
  IndexEntry e;
  e.id = st.integer(0);
  e.path = st.text(1);
  e.hash = st.text(2);
  e.file_size = st.integer(3);
  e.status = st.text(4) == "ok" ? EntryStatus::ok : EntryStatus::failed;
  e.error = st.text(5);
  e.format_version = static_cast<int>(st.integer(6));
  e.seconds = st.real(7);
  if (with_signature) e.signature = st.blob(8);
  return e;
}

}  // namespace

ShapeIndex::ShapeIndex(const std::string& path, Mode mode) : path_(path) {
  std::error_code ec;
  bool exists = fs::exists(path, ec);
  if (mode == Mode::read_only && !exists) throw InvalidInputError(path + ": no such index database");
  if (exists && fs::is_directory(path, ec)) throw InvalidInputError(path + ": is a directory, not an index database");
  int flags = mode == Mode::read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  flags |= SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    std::string m = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw InvalidInputError(path + ": cannot open index database: " + m);
  }
  try {
    sqlite3_busy_timeout(db_, 10000);
    sqlite3_extended_result_codes(db_, 1);
    std::int64_t app_id = 0, version = 0, tables = 0;
    try {
      app_id = pragma_int(db_, path, "PRAGMA application_id");
      version = pragma_int(db_, path, "PRAGMA user_version");
      tables = pragma_int(db_, path, "SELECT count(*) FROM sqlite_master");
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(path + ": not a valid index database (corrupt, truncated or not SQLite): " +
                              sqlite3_errmsg(db_));
    }
    if (app_id == 0 && tables == 0) {
      // An empty (new or zero-length) database.
      if (mode == Mode::read_only) throw InvalidInputError(path + ": empty database, not an index (run reebtool index)");
      exec(db_, path, "PRAGMA journal_mode=WAL");
      exec(db_, path, "BEGIN IMMEDIATE");
      exec(db_, path, kSchema);
      exec(db_, path, ("PRAGMA application_id=" + std::to_string(kIndexApplicationId)).c_str());
      exec(db_, path, ("PRAGMA user_version=" + std::to_string(kIndexSchemaVersion)).c_str());
      exec(db_, path, "COMMIT");
    } else {
      if (app_id != kIndexApplicationId)
        throw InvalidInputError(path + ": SQLite database but not a reebtool index (application_id " +
                                std::to_string(app_id) + ")");
      if (version != kIndexSchemaVersion)
        throw InvalidInputError(path + ": index schema version " + std::to_string(version) +
                                ", this reebtool reads version " + std::to_string(kIndexSchemaVersion));
      std::string check = integrity_check();
      if (check != "ok") throw InvalidInputError(path + ": index database is corrupt: " + check);
      if (mode == Mode::read_write) exec(db_, path, "PRAGMA journal_mode=WAL");
    }
    // Per-transaction durability against process death; WAL keeps readers unblocked.
    exec(db_, path, "PRAGMA synchronous=NORMAL");
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

ShapeIndex::~ShapeIndex() {
  if (db_) sqlite3_close(db_);
}

ShapeIndex::ShapeIndex(ShapeIndex&& other) noexcept : path_(std::move(other.path_)), db_(other.db_) {
  other.db_ = nullptr;
}

ShapeIndex& ShapeIndex::operator=(ShapeIndex&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close(db_);
    path_ = std::move(other.path_);
    db_ = other.db_;
    other.db_ = nullptr;
  }
  return *this;
}

std::string ShapeIndex::integrity_check() const {
  try {
    Statement st(db_, path_, "PRAGMA integrity_check");
    std::string first = st.step() ? st.text(0) : std::string("no answer");
    return first;
  } catch (const InvalidInputError&) {
    return sqlite3_errmsg(db_);
  }
}

std::size_t ShapeIndex::size() const {
  return static_cast<std::size_t>(pragma_int(db_, path_, "SELECT count(*) FROM shapes"));
}

std::optional<IndexEntry> ShapeIndex::find(const std::string& path) const {
  Statement st(db_, path_,
               "SELECT id, path, hash, file_size, status, error, format_version, seconds, signature "
               "FROM shapes WHERE path = ?1");
  st.bind(1, path);
  if (!st.step()) return std::nullopt;
  return read_entry(st, true);
}

std::vector<IndexEntry> ShapeIndex::entries(bool with_signatures) const {
  Statement st(db_, path_,
               with_signatures ? "SELECT id, path, hash, file_size, status, error, format_version, seconds, signature "
                                 "FROM shapes ORDER BY path"
                               : "SELECT id, path, hash, file_size, status, error, format_version, seconds "
                                 "FROM shapes ORDER BY path");
  std::vector<IndexEntry> out;
  while (st.step()) out.push_back(read_entry(st, with_signatures));
  return out;
}

void ShapeIndex::put(const IndexEntry& e) {
  // A single statement is its own (atomic, durable) transaction.
  Statement st(db_, path_,
               "INSERT INTO shapes (path, hash, file_size, status, error, format_version, signature, seconds) "
               "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8) "
               "ON CONFLICT(path) DO UPDATE SET hash = excluded.hash, file_size = excluded.file_size, "
               "status = excluded.status, error = excluded.error, format_version = excluded.format_version, "
               "signature = excluded.signature, seconds = excluded.seconds, indexed_at = datetime('now')");
  st.bind(1, e.path);
  st.bind(2, e.hash);
  st.bind(3, e.file_size);
  st.bind(4, std::string(e.status == EntryStatus::ok ? "ok" : "failed"));
  st.bind(5, e.error);
  st.bind(6, static_cast<std::int64_t>(e.format_version));
  st.bind_blob(7, e.signature);
  st.bind(8, e.seconds);
  st.step();
}

void ShapeIndex::remove(const std::string& path) {
  Statement st(db_, path_, "DELETE FROM shapes WHERE path = ?1");
  st.bind(1, path);
  st.step();
}

std::vector<std::string> collect_mesh_files(const std::vector<std::string>& paths) {
  static const std::set<std::string> exts = {".off", ".obj", ".ply", ".stl", ".om"};
  auto is_mesh = [](const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return exts.count(e) > 0;
  };
  std::set<std::string> out;
  for (const auto& p : paths) {
    std::error_code ec;
    if (!fs::exists(p, ec)) throw InvalidInputError(p + ": no such file or folder");
    if (fs::is_directory(p, ec)) {
      for (auto it = fs::recursive_directory_iterator(p, fs::directory_options::skip_permission_denied, ec);
           it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) throw InvalidInputError(p + ": cannot list folder: " + ec.message());
        if (it->is_regular_file(ec) && is_mesh(it->path())) out.insert(fs::canonical(it->path()).string());
      }
      if (ec) throw InvalidInputError(p + ": cannot list folder: " + ec.message());
    } else {
      out.insert(fs::canonical(p).string());  // an explicit file is taken whatever its extension
    }
  }
  return {out.begin(), out.end()};
}

IndexReport index_files(ShapeIndex& index, const std::vector<std::string>& files, const IndexParams& params) {
  if (!params.signature) throw InvalidInputError("index_files: no signature function given");
  if (params.jobs < 1) throw InvalidInputError("index_files: jobs must be >= 1, got " + std::to_string(params.jobs));
  const auto t0 = std::chrono::steady_clock::now();

  // Snapshot of what is there (the writer below is the only one changing it).
  struct Known {
    std::string hash;
    int version;
    bool ok;
  };
  std::unordered_map<std::string, Known> known;
  for (auto& e : index.entries(false)) known[e.path] = {e.hash, e.format_version, e.status == EntryStatus::ok};

  struct Result {
    IndexEntry entry;
    bool skipped = false;
  };
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<Result> queue;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};

  auto worker = [&] {
    for (;;) {
      if (stop) return;
      std::size_t i = next++;
      if (i >= files.size()) return;
      Result r;
      r.entry.path = files[i];
      r.entry.format_version = params.format_version;
      try {
        r.entry.hash = content_hash(files[i]);
        std::error_code ec;
        r.entry.file_size = static_cast<std::int64_t>(fs::file_size(files[i], ec));
        auto it = known.find(files[i]);
        if (it != known.end() && it->second.hash == r.entry.hash && it->second.version == params.format_version &&
            (it->second.ok || !params.retry_failed)) {
          r.skipped = true;
        } else {
          auto s0 = std::chrono::steady_clock::now();
          r.entry.signature = params.signature(files[i]);
          r.entry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
          r.entry.status = EntryStatus::ok;
        }
      } catch (const std::exception& e) {
        r.entry.status = EntryStatus::failed;
        r.entry.error = e.what();
        r.entry.signature.clear();
        if (r.entry.hash.empty()) r.entry.hash = "unreadable";
      } catch (...) {
        r.entry.status = EntryStatus::failed;
        r.entry.error = "unknown error";
        r.entry.signature.clear();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        queue.push_back(std::move(r));
      }
      ready.notify_one();
    }
  };

  const int jobs = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(params.jobs),
                                                          std::max<std::size_t>(1, files.size())));
  std::vector<std::thread> threads;
  IndexReport report;
  report.files = files.size();
  std::exception_ptr error;
  try {
    for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
    report_progress(params.progress, "index", 0.0);
    for (std::size_t done = 0; done < files.size(); ++done) {
      Result r;
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready.wait(lock, [&] { return !queue.empty(); });
        r = std::move(queue.front());
        queue.pop_front();
      }
      if (r.skipped) {
        ++report.skipped;
      } else {
        index.put(r.entry);  // one transaction per shape
        if (r.entry.status == EntryStatus::ok) {
          ++report.indexed;
        } else {
          ++report.failed;
          report.failures.emplace_back(r.entry.path, r.entry.error);
        }
      }
      report_progress(params.progress, "index", static_cast<double>(done + 1) / static_cast<double>(files.size()));
    }
  } catch (...) {
    error = std::current_exception();
  }
  stop = true;
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace reeb::retrieval
