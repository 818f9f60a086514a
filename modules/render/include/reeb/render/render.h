#pragma once
/// \file
/// A small CPU software renderer: z-buffered triangles with Lambert + ambient
/// shading, per-face or per-vertex colours, and an overlay of line segments and
/// points (a skeleton) drawn over the mesh. Writes PNG with libpng. No display.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"

namespace reeb::render {

using Color = std::array<std::uint8_t, 3>;

/// A line segment of the overlay (e.g. a bone), in world coordinates.
struct Segment {
  Vec3 a, b;
  Color color{40, 40, 40};
  double width = 3.0;  ///< line width in output pixels
};

/// A point of the overlay (e.g. a joint), drawn as a disc, in world coordinates.
struct Point {
  Vec3 position;
  Color color{220, 30, 30};
  double radius = 5.0;  ///< disc radius in output pixels
};

/// Everything that controls one picture. Defaults give a pleasant 3/4 front
/// view (+y up, looking from +z and a bit from the right and above), with the
/// bounding box fitted to the image.
struct RenderParams {
  int width = 800;                        ///< image width in pixels
  int height = 800;                       ///< image height in pixels
  Vec3 view{0.55, 0.35, 1.0};             ///< direction from the object towards the camera
  Vec3 up{0, 1, 0};                       ///< world direction that appears upwards
  bool perspective = false;               ///< false: orthographic projection
  double fov_degrees = 30;                ///< vertical field of view of the perspective camera
  double margin = 0.05;                   ///< empty border, as a fraction of the image size
  /// Region to fit in the image (min, max corners); empty = bounding box of the
  /// mesh and the overlay. Give the same box to every frame of an animation.
  std::optional<std::array<Vec3, 2>> fit_box;
  Color background{255, 255, 255};        ///< background colour
  Color base_color{200, 200, 205};        ///< mesh colour when no per-face/per-vertex colours are given
  std::vector<Color> face_colors;         ///< #F colours (per face), or empty
  std::vector<Color> vertex_colors;       ///< #V colours (interpolated), or empty; face_colors win
  bool smooth_shading = true;             ///< true: interpolated vertex normals; false: flat faces
  double ambient = 0.3;                   ///< ambient light fraction
  double diffuse = 0.7;                   ///< Lambert light fraction
  Vec3 light{-0.4, 0.6, 1.0};             ///< light direction in camera space (x right, y up, z towards viewer)
  std::vector<Segment> segments;          ///< overlay line segments (drawn after the mesh)
  std::vector<Point> points;              ///< overlay points (drawn after the segments)
  bool overlay_depth_test = false;        ///< false: overlay always on top; true: hidden by the mesh
  Color outline{25, 25, 25};              ///< outline colour of overlay segments and points
  double outline_width = 1.0;             ///< outline thickness in output pixels (0 = none)
  int supersample = 2;                    ///< anti-aliasing: s x s samples per pixel (1 = none)
};

/// An 8-bit RGB image, row-major from the top-left, 3 bytes per pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes
  /// Colour of pixel (x, y) (no bounds check beyond assert).
  Color at(int x, int y) const;
};

/// Renders `mesh` (faces, positions) with `params`. Reads no properties: pass
/// colours explicitly (see label_color, scalar_color, colors_from_labels,
/// colors_from_scalar). Both sides of every face are lit (open or inward-facing
/// meshes render correctly). Complexity O(F + V + W*H*s^2) plus the covered
/// pixels of each triangle. Throws InvalidInputError on bad sizes (image
/// dimensions outside [1, 16384], colour arrays of the wrong length, non-finite
/// points, bad supersample factor).
Image render(const Mesh& mesh, const RenderParams& params);

/// Writes `image` as an 8-bit RGB PNG with libpng. Throws InvalidInputError
/// naming the path when the file cannot be created or written, or when the image
/// is inconsistent (rgb.size() != 3 * width * height).
void write_png(const Image& image, const std::string& path);

/// Reads an 8-bit (or 16-bit, stripped) PNG back as RGB (alpha dropped, grey
/// expanded). Throws InvalidInputError naming the path when it is not a PNG.
Image read_png(const std::string& path);

/// Distinct colours for labels (bones, segments, components): a 20-colour
/// palette of clearly different hues, then generated hues (golden-ratio steps)
/// for larger labels. Negative labels get a neutral grey.
Color label_color(int label);

/// Sequential colormap (viridis-like, dark blue -> green -> yellow) for t in
/// [0, 1]; t is clamped, NaN gives grey.
Color scalar_color(double t);

/// Diverging colormap (blue -> light grey -> red) for t in [0, 1]; 0.5 is the
/// neutral middle. Suited to signed quantities (curvature index: concave blue).
Color diverging_color(double t);

/// One colour per label (label_color of each).
std::vector<Color> colors_from_labels(const std::vector<int>& labels);

/// One colour per value: t = (x - lo) / (hi - lo) through scalar_color, or
/// diverging_color when `diverging`. When lo >= hi the range is taken from the
/// finite values (their min and max). O(n).
std::vector<Color> colors_from_scalar(const std::vector<double>& values, double lo = 0, double hi = 0,
                                      bool diverging = false);

}  // namespace reeb::render
