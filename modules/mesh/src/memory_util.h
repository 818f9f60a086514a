#pragma once
// Internal helpers of the mesh module for file data; the large-array helpers
// shared with the other modules are in reeb/mesh/big_vector.h.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "reeb/mesh/big_vector.h"  // advise_huge, huge_alloc, BigVector, reserve_huge, ...

namespace reeb::detail {

/// The bytes of a file: a read-only private mapping of a regular file
/// (populated at once: no page fault per 4 KiB), else a copy read in blocks.
class FileData {
 public:
  /// Throws InvalidInputError "PATH: ..." when the path is a directory, cannot be opened or read.
  explicit FileData(const std::string& path);
  ~FileData();
  FileData(const FileData&) = delete;
  FileData& operator=(const FileData&) = delete;
  std::string_view view() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  void* map_ = nullptr;  // non-null when mapped
  std::string copy_;     // used when not mapped
};

}  // namespace reeb::detail
