#pragma once
// Helpers shared by the subcommands: progress display, JSON output.

#include <nlohmann/json.hpp>

#include <string>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"

namespace reebtool {

using json = nlohmann::json;

/// A progress callback that draws "stage  42%" on stderr when stderr is a
/// terminal and --quiet is off; otherwise a no-op (empty function).
reeb::ProgressCallback make_progress();

/// Ends a progress line started by make_progress() (no-op when none was drawn).
void end_progress();

/// [x, y, z] as a JSON array.
json to_json(const reeb::Vec3& p);

/// Writes `j` to `path` ("-" = stdout), indented, with a final newline.
/// Throws reeb::InvalidInputError when the file cannot be written.
void write_json(const json& j, const std::string& path);

/// Writes `text` (a dumped JSON document) like write_json writes its dump.
void write_text(const std::string& text, const std::string& path);

/// Prints a line to stderr unless --quiet.
void note(const std::string& line);

}  // namespace reebtool
