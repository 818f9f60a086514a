#pragma once
/// \file
/// Progress reporting: libraries never print (STYLE.md rule 8); long
/// computations call an optional callback from their params struct.

#include <functional>
#include <string_view>

namespace reeb {

/// Called with a stage name and the completed fraction of that stage in [0, 1].
using ProgressCallback = std::function<void(std::string_view stage, double fraction)>;

/// Calls `cb` when it is set.
inline void report_progress(const ProgressCallback& cb, std::string_view stage, double fraction) {
  if (cb) cb(stage, fraction);
}

}  // namespace reeb
