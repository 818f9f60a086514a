#pragma once
/// \file
/// Girth of a limb measured on cross-sections perpendicular to its skeleton
/// (beyond the thesis, seventh session; docs/skeleton.md "Seventh session").
/// The thesis measures a limb on the level sets of f_I (its contours); at a
/// bent joint those cut the limb obliquely. A plane through a skeleton point
/// with the skeleton's tangent as normal cuts it square instead.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/skeleton/filter.h"

namespace reeb::skeleton {

/// A read-only view of one value per vertex (f_I), from any std::vector<double>
/// whatever its allocator (the pipeline keeps f_I in huge-page memory). The
/// vector must outlive the view.
class VertexValues {
 public:
  VertexValues() = default;
  template <class Alloc>
  VertexValues(const std::vector<double, Alloc>& v) : data_(v.data()), size_(v.size()) {}  // NOLINT: implicit on purpose
  std::size_t size() const { return size_; }
  double operator[](std::size_t i) const { return data_[i]; }

 private:
  const double* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Reusable buffers of section_perimeter (one per thread).
struct SectionScratch {
  std::vector<std::uint64_t> keys;   ///< crossing edge of each segment end
  std::vector<Vec3> ends;            ///< the two end points of each segment
  std::vector<int> order, uf;
  std::vector<double> length, angle, area;
  std::vector<int> face_stamp;       ///< per mesh face: last arc (+1) that collected it (arc_sections)
};

/// One closed section loop.
struct SectionLoop {
  double perimeter = NAN;  ///< length of the loop polygon
  double area = NAN;       ///< area it encloses (in the plane)
};

/// The loop of `mesh` ∩ plane(p, normal) that winds around p, the plane being
/// cut with the triangles `faces` only (face indices). Loops are chained
/// through the mesh edges they cross; a loop counts when it is closed within
/// `faces` and its winding angle about p (in the plane) is at least 1.5 pi.
/// Of several such loops the shortest is returned (the innermost). NaN fields
/// when there is none (the plane leaves `faces`, or p lies outside).
/// O(#faces log #faces).
SectionLoop section_loop(const Mesh& mesh, const std::vector<int>& faces, const Vec3& p, const Vec3& normal,
                         SectionScratch& scratch);
/// section_loop(...).perimeter.
double section_perimeter(const Mesh& mesh, const std::vector<int>& faces, const Vec3& p, const Vec3& normal,
                         SectionScratch& scratch);

/// The perpendicular cross-sections of one Reeb arc, on the grid of its g signal.
struct SectionSignal {
  UniformSignal girth;          ///< section girth 2 sqrt(pi area) (the circumference of a disc of the section's area:
                                ///< robust to surface noise, unlike the loop's length) on the arc's f_I grid (resample_arc
                                ///< of its vertices), NaN-free (sections without a loop are interpolated from their neighbours)
  UniformSignal contour;        ///< the f_I contour perimeter on the same grid (for comparison)
  std::vector<Vec3> axis;       ///< the smoothed skeleton point at each grid sample
  int sections = 0;             ///< planes cut
  int closed = 0;               ///< ... of which gave a loop around the skeleton point (and were kept)
  int cap_dropped = 0;          ///< closed sections dropped within their own radius of an extremum end (see arc_sections)
  long faces_tested = 0;        ///< candidate faces over all planes (the cost)
  std::vector<std::size_t> kept_at;  ///< grid index of each kept closed section (for plots and diagnostics)
  std::vector<double> kept_girth;    ///< ... and its girth
};

/// Parameters of arc_sections.
struct SectionParams {
  double samples_per_unit = 512;  ///< grid density (as SkeletonParams::samples_per_unit)
  double axis_cutoff = 8;         ///< Gaussian low-pass (cycles per unit f_I) of the contour barycenters that give the axis
  double sections_per_unit = 64;  ///< planes per unit of f_I (at most one per grid sample)
  double window = 2;              ///< candidate faces: those within window x local radius of the plane's point, in f_I
};

/// Cuts the arc `arc` of `graph` (computed on `mesh`, with f_I = fi) by planes
/// perpendicular to its smoothed axis: the contour barycenters of its vertices
/// resampled on the arc's f_I grid and Gaussian-filtered at axis_cutoff; at
/// every 1/sections_per_unit of f_I a plane through the axis point with the
/// axis tangent as normal, cut with the arc's faces (faces with a vertex on the
/// arc) whose f_I lies within window x (contour perimeter / 2 pi) / axis speed
/// of the point. At an end of the arc that is an extremum node (a tip or the
/// root), the closed sections whose axis point lies within their own radius
/// (girth / 2 pi) of the extremum's vertex are dropped, walking in from that
/// end until one does not (the cap: the axis bends to the vertex on the
/// surface and the planes cut it obliquely). Each face is cut by O(window x radius x sections_per_unit)
/// planes, so the whole graph costs O(F) for a fixed shape scale. Empty
/// signals for arcs with fewer than 3 grid samples.
SectionSignal arc_sections(const Mesh& mesh, const reebgraph::ReebGraph& graph, int arc, VertexValues fi,
                           const SectionParams& params, LowPassFilter& filter, SectionScratch& scratch);

/// The girth of arc_sections (default SectionParams, grid density samples_per_unit, axis filtered at `cutoff`),
/// Gaussian-filtered at `cutoff`: the signal of SkeletonParams::section_prominence, on the grid of the arc's g.
/// With `measured`: the grid range [first, last] between the first and the last section kept (where the girth is
/// measured rather than extended); {1, 0} when none was. With `axis`: the filtered axis (one point per grid sample).
UniformSignal section_girth(const Mesh& mesh, const reebgraph::ReebGraph& graph, int arc, VertexValues fi,
                            double samples_per_unit, double cutoff, LowPassFilter& filter, SectionScratch& scratch,
                            std::pair<std::size_t, std::size_t>* measured = nullptr, std::vector<Vec3>* axis = nullptr);

/// Beyond the thesis (SkeletonParams::section_bend): the turning angle (radians) of a limb's axis at every grid
/// sample i of `girth` (the filtered section girth, same grid as `axis`): the angle between the chords
/// axis[i] - axis[i - h] and axis[i + h] - axis[i], with h `reach` local radii (girth / 2 pi) of arc length each
/// side; NaN where either chord leaves the measured range [lo, hi] or has no length. A joint bent far has
/// its girth filled on the inner side of the bend (no girth minimum) but turns the axis. O(n h).
struct AxisTurning {
  std::vector<double> angle;            ///< per grid sample (radians; NaN: undefined)
  std::vector<std::size_t> from, to;    ///< per grid sample: the chords' outer ends (i - h, i + h)
};
AxisTurning axis_turning(const UniformSignal& girth, const std::vector<Vec3>& axis, std::size_t lo, std::size_t hi,
                         double reach = 1.0);

/// The strict local maxima of `turning.angle` of at least `min_angle` (radians), highest first thinned to be
/// `delta` (f_I, on the grid of `turning`, step `step`) apart from each other and from every index of `taken`
/// (the girth minima, which win), and without a `taken` index within their own chords and half again (the same
/// joint, its girth minimum beside its turn); returned in increasing order.
std::vector<std::size_t> bend_maxima(const AxisTurning& turning, double step, double delta, double min_angle,
                                     const std::vector<std::size_t>& taken);

}  // namespace reeb::skeleton
