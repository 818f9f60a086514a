#pragma once
/// \file
/// The persistent shape index (SQLite): one row per shape file with its
/// canonical path, a content hash of the file bytes, the signature blob and
/// its format version, and a status (ok / failed with the error message).
///
/// Crash safety: the database runs in WAL mode and every shape is committed
/// in its own transaction, so killing the indexer at any moment (SIGKILL
/// included) leaves a valid index holding every shape committed so far; a
/// rerun skips those (unchanged hash) and completes the rest. Readers (queries)
/// use their own connection and run while an indexer writes.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reeb/mesh/progress.h"

struct sqlite3;

namespace reeb::retrieval {

/// Version of the database layout (tables, columns). Stored as PRAGMA user_version.
inline constexpr int kIndexSchemaVersion = 1;
/// PRAGMA application_id of a reebtool index ("REEB").
inline constexpr std::int32_t kIndexApplicationId = 0x52454542;

/// 64-bit FNV-1a of a byte range, continuing from `state`.
std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t state = 14695981039346656037ULL);

/// FNV-1a 64 of the bytes of the file at `path`, as 16 lower-case hex digits.
/// Throws InvalidInputError when the file cannot be read. O(file size).
std::string content_hash(const std::string& path);

/// Status of one indexed shape.
enum class EntryStatus { ok, failed };

/// One row of the index.
struct IndexEntry {
  std::int64_t id = 0;                  ///< row id (assigned by the database)
  std::string path;                     ///< canonical absolute path of the mesh file
  std::string hash;                     ///< content_hash() of the file when it was indexed
  std::int64_t file_size = 0;           ///< bytes
  EntryStatus status = EntryStatus::ok;
  std::string error;                    ///< why the signature failed (status failed), else empty
  int format_version = 0;               ///< version of the signature blob format
  std::vector<std::uint8_t> signature;  ///< serialised signature (empty when failed)
  double seconds = 0;                   ///< time spent computing the signature
};

/// An open index database (one SQLite connection; not shared between threads).
class ShapeIndex {
 public:
  enum class Mode { read_only, read_write };

  /// Opens (read_write: creates when absent) the index at `path`. Checks that
  /// the file is a SQLite database, that it is a reebtool index of schema
  /// kIndexSchemaVersion, and runs PRAGMA integrity_check. Throws
  /// InvalidInputError naming the file on any of these failures (corrupt,
  /// truncated, foreign database, newer schema, missing file in read_only).
  /// O(database size) for the integrity check.
  explicit ShapeIndex(const std::string& path, Mode mode = Mode::read_write);
  ~ShapeIndex();
  ShapeIndex(ShapeIndex&& other) noexcept;
  ShapeIndex& operator=(ShapeIndex&& other) noexcept;
  ShapeIndex(const ShapeIndex&) = delete;
  ShapeIndex& operator=(const ShapeIndex&) = delete;

  const std::string& path() const { return path_; }

  /// Number of rows (ok + failed).
  std::size_t size() const;
  /// The row of `path` (canonical absolute path), or nullopt.
  std::optional<IndexEntry> find(const std::string& path) const;
  /// Every row in path order; signature blobs only when `with_signatures`.
  std::vector<IndexEntry> entries(bool with_signatures = true) const;
  /// Inserts or replaces the row of entry.path in one transaction (the id is ignored).
  void put(const IndexEntry& entry);
  /// Deletes the row of `path` when present.
  void remove(const std::string& path);
  /// Runs PRAGMA integrity_check; returns "ok" or SQLite's first complaint.
  std::string integrity_check() const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

/// Computes the signature blob of one mesh file; throws (reeb::Error or any
/// std::exception) when the mesh cannot be processed. Called concurrently
/// from several threads: it must not share mutable state.
using SignatureFunction = std::function<std::vector<std::uint8_t>(const std::string& path)>;

/// Parameters of index_files().
struct IndexParams {
  SignatureFunction signature;  ///< required: computes the blob of one file
  int format_version = 1;       ///< blob format; rows of another version are recomputed
  int jobs = 2;                 ///< worker threads computing signatures (one writer thread commits)
  bool retry_failed = false;    ///< recompute rows that failed before even when the hash is unchanged
  ProgressCallback progress;    ///< stage "index", fraction of files done (called from the writer)
};

/// What index_files() did.
struct IndexReport {
  std::size_t files = 0;    ///< files considered
  std::size_t indexed = 0;  ///< signatures computed and committed (status ok)
  std::size_t skipped = 0;  ///< unchanged hash and format version: left as they were
  std::size_t failed = 0;   ///< recorded with their error
  std::vector<std::pair<std::string, std::string>> failures;  ///< (path, error) of the failed ones
  double seconds = 0;       ///< wall time
};

/// Expands `paths` (files or folders, searched recursively) into the sorted,
/// de-duplicated list of canonical paths of mesh files (extensions off, obj,
/// ply, stl, om; case-insensitive). Throws InvalidInputError for a path that
/// does not exist. O(number of directory entries).
std::vector<std::string> collect_mesh_files(const std::vector<std::string>& paths);

/// Indexes `files` into `index`: hashes each file, skips it when the index
/// holds the same hash and format version (a row that failed is skipped too,
/// unless params.retry_failed), otherwise computes
/// its signature on one of params.jobs worker threads and commits the row
/// (ok or failed with its error) from the calling thread, one transaction
/// per file. A failing mesh never stops the run; a database error does
/// (throws after the workers stopped). O(sum of signature costs / jobs).
IndexReport index_files(ShapeIndex& index, const std::vector<std::string>& files, const IndexParams& params);

}  // namespace reeb::retrieval
