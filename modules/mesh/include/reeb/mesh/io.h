#pragma once
/// \file
/// Loading and saving meshes: OFF, OBJ, PLY (ascii and binary), STL (ascii and
/// binary) and OpenMesh's `.om` (which keeps persistent properties, i.e. every
/// property published through reeb/mesh/attributes.h).
///
/// The loader never loses faces silently: it counts the faces the file
/// declares, and every face it does not keep is counted in
/// LoadReport::dropped_faces with a reason. Repairs that keep the shape are
/// made and reported; everything else is rejected with InvalidInputError
/// ("PATH: problem"). The policy is documented in docs/mesh.md.

#include <cstddef>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb {

/// What the loader saw and did.
struct LoadReport {
  std::string path;                      ///< the path given to load_mesh
  std::string format;                    ///< "off", "obj", "ply-ascii", "ply-binary", "stl-ascii", "stl-binary", "om"
  std::size_t declared_vertices = 0;     ///< vertices as the file declared them (before merging / removal)
  std::size_t declared_faces = 0;        ///< faces (polygons) as the file declared them
  std::size_t dropped_faces = 0;         ///< declared faces that are not in the mesh
  std::vector<std::string> drop_reasons; ///< one line per reason, with its count
  std::vector<std::string> repairs;      ///< human-readable, e.g. "flipped 1 face to orient consistently"
  std::size_t triangulated_polygons = 0; ///< polygons with more than 3 vertices split into triangles
  std::size_t flipped_faces = 0;         ///< faces flipped to make the orientation consistent
  std::size_t merged_vertices = 0;       ///< exact duplicate vertices merged (STL)
  std::size_t removed_vertices = 0;      ///< unreferenced (isolated) vertices removed
  std::size_t split_vertices = 0;        ///< non-manifold vertices split (only with LoadParams::split_nonmanifold_vertices)
};

/// Loader options.
struct LoadParams {
  /// Make the shape-preserving repairs (orientation, STL duplicate vertices,
  /// unreferenced vertices, duplicate faces). When false, a file that needs a
  /// repair is rejected instead (unreferenced vertices are then kept).
  bool repair = true;
  /// Split each non-manifold ("bow-tie") vertex into one vertex per fan of
  /// faces instead of rejecting the file. Off by default: the file's
  /// connectivity is then changed, which is not a shape-preserving repair.
  bool split_nonmanifold_vertices = false;
};

/// Reads a triangle mesh from `path`; the format comes from the extension
/// (.off .obj .ply .stl .om, case-insensitive).
///
/// Polygons with more than 3 vertices are fan-triangulated (reported). Faces
/// with fewer than 3 distinct vertices and exact duplicates of an earlier
/// face are dropped (counted, with reasons). With `params.repair`: an
/// inconsistently oriented but orientable surface is re-oriented by a BFS over
/// the face graph (the majority orientation of each component is kept), exact
/// duplicate STL vertices are merged, unreferenced vertices are removed; each
/// repair is reported.
///
/// Throws InvalidInputError ("PATH: problem") for: unreadable, empty or
/// truncated file, unknown format, no faces, a face index out of range, a
/// NaN or infinite coordinate, an edge shared by 3 or more faces, a
/// non-manifold vertex (its faces form more than one fan) unless
/// `params.split_nonmanifold_vertices`, a non-orientable component (Möbius
/// strip, Klein bottle).
///
/// Fills `report` when given. Publishes nothing except what an `.om` file
/// carries (its persistent properties are restored).
/// Complexity: O(file size + F log(max valence)).
Mesh load_mesh(const std::string& path, LoadReport* report = nullptr, const LoadParams& params = {});

/// Writer options.
struct SaveParams {
  /// PLY and STL: write the binary variant (little endian); OFF and OBJ are always text.
  bool binary = true;
};

/// Writes `mesh` to `path`, the format from the extension: off, obj, ply
/// (binary little endian with double coordinates unless !params.binary),
/// stl (binary float32 unless !params.binary), om (OpenMesh binary with every
/// persistent property). Text formats print coordinates with 17 significant
/// digits, so a save/load round trip is exact (except STL, single precision).
/// Deleted elements are skipped. Throws InvalidInputError on an unknown
/// extension or when the file cannot be written. O(V + F).
void save_mesh(const Mesh& mesh, const std::string& path, const SaveParams& params = {});

/// Lower-case extension of `path` without the dot ("" when none).
std::string mesh_extension(const std::string& path);

}  // namespace reeb
