#pragma once
// Helpers shared by the subcommands: progress display, JSON output.

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>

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

/// Writes the concatenation of `parts` to the file `path`, replacing its
/// contents: the file is opened without O_TRUNC, written from its start, then
/// cut to the written length when it was longer. Same bytes, permissions and
/// inode as an std::ofstream would leave, but an existing file's blocks are not
/// freed first: on ext4, truncating a file whose last contents are still being
/// written back waits for that writeback (2-5 ms measured when a command is
/// re-run with the same output), and truncation to zero makes the close start
/// the next writeback. Throws reeb::InvalidInputError "PATH: cannot open for
/// writing" / "PATH: write failed".
void write_file(const std::string& path, std::initializer_list<std::string_view> parts);

/// Writes `j` to `path` ("-" = stdout), indented, with a final newline.
/// Throws reeb::InvalidInputError when the file cannot be written.
void write_json(const json& j, const std::string& path);

/// Writes `text` (a dumped JSON document) like write_json writes its dump.
void write_text(const std::string& text, const std::string& path);

/// Prints a line to stderr unless --quiet.
void note(const std::string& line);

}  // namespace reebtool
