#pragma once
/// \file
/// Positions-only reading of OBJ and OFF animation frames (private to the
/// dynamic module). Frames 1..n of an animation repeat the first frame's
/// connectivity; parsing them fully (load_mesh: soup, triangulation,
/// orientation, fan checks, OpenMesh build) costs ~10x more than reading
/// their vertex lines. A frame is read positions-only when the bytes that
/// define its connectivity are those of the first frame; anything else (other
/// formats, other bytes, a line load_mesh would reject) is left to load_mesh.

#include <cstddef>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::dynamic::detail {

/// The connectivity bytes of a text frame and its vertex positions.
///   OBJ: for every line in file order, "v\n" for a vertex line and the raw
///        bytes of a face line ("f ...", newline included); all other lines
///        (vt, vn, comments, groups) are ignored, as load_mesh ignores them.
///        The "v\n" markers keep the interleaving, which negative face
///        indices depend on.
///   OFF: "nv nf\n" followed by every byte after the last vertex line.
struct FrameText {
  std::string layout;        ///< connectivity bytes (see above)
  std::vector<Vec3> points;  ///< vertex positions in file order
};

/// Result of read_frame_text.
enum class FrameRead {
  ok,           ///< points read; layout equals the reference (or was recorded)
  differs,      ///< the connectivity bytes differ from the reference
  unsupported,  ///< not OBJ/OFF, unreadable, or a line the fast reader does not accept
};

/// Reads `path` (extension obj or off). With `reference` null, records the
/// layout in `out.layout`; otherwise compares it with `*reference` while
/// reading, without storing it, and returns `differs` on the first byte that
/// differs. `buffer` is scratch space for the file bytes (reused across
/// calls). Never throws on bad content (returns `unsupported`; load_mesh then
/// gives the precise error); throws std::bad_alloc only. O(file size).
FrameRead read_frame_text(const std::string& path, const std::string* reference, FrameText& out,
                          std::string& buffer);

}  // namespace reeb::dynamic::detail
