#pragma once
/// \file
/// Control skeleton extraction (thesis chapter 6, SPEC.md §5): contour
/// contraction along the arcs of the enhanced Reeb graph, constriction
/// detection from the low-pass filtered contour measure g (eq. 6.4-6.6),
/// joints, bones, the joint hierarchy and the vertex-to-bone map.

#include <array>
#include <string>
#include <vector>

#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/skeleton/filter.h"

namespace reeb::skeleton {

/// What a joint stands for.
enum class JointType : int {
  root = 0,          ///< the minimum of f of a component (root of its hierarchy)
  branch = 1,        ///< a saddle of f (a bifurcation or junction of the skeleton)
  extremity = 2,     ///< a maximum of f (the tip of a protrusion)
  constriction = 3,  ///< a negative local minimum of the filtered contour measure (eq. 6.4-6.6)
};

/// "root", "branch", "extremity", "constriction".
const char* joint_type_name(JointType type);
/// Inverse of joint_type_name; throws InvalidInputError on other strings.
JointType parse_joint_type(const std::string& name);

/// One joint of the control skeleton.
struct Joint {
  int id = -1;
  JointType type = JointType::root;
  int parent = -1;      ///< parent joint in the hierarchy, -1 for a root
  Vec3 position{0, 0, 0};
  int component = 0;    ///< mesh component (one hierarchy per component)
  int vertex = -1;      ///< the mesh vertex whose contour defines the joint (node vertex or constriction vertex)
  int arc = -1;         ///< for a constriction or a protrusion base (SkeletonParams::limb_base_offset): its Reeb arc; -1 for node joints
  double f_initial = 0; ///< f_I at the joint (position along the graph, SPEC §3)
  double g_hat = 0;     ///< filtered contour measure at a constriction (0 for node joints)
};

/// A rigid segment between two consecutive joints along one Reeb arc.
struct Bone {
  int id = -1;
  int from = -1;        ///< the parent-side joint
  int to = -1;          ///< the child-side joint
  int arc = -1;         ///< the Reeb arc it lies on
  bool tree = true;     ///< false for the bone that closes a loop of the graph (genus > 0): to's parent is not from
  std::vector<Vec3> polyline;  ///< contour barycenters from `from` to `to` (contour contraction, §6.2.1)
};

/// The per-arc signals, kept for plots and tests.
struct ArcSignal {
  int arc = -1;
  UniformSignal g;      ///< contour measure g resampled on a uniform f_I grid (eq. 6.4)
  UniformSignal g_hat;  ///< its low-pass filtered version (eq. 6.6)
  UniformSignal g_smooth;  ///< its Gaussian-filtered version (for SkeletonParams::min_depth; empty when min_depth <= 0)
  UniformSignal perimeter;  ///< Gaussian-filtered contour perimeter on the same grid (only when SkeletonParams::perimeter_prominence > 0)
  UniformSignal section;    ///< Gaussian-filtered perpendicular section girth on the same grid (only when SkeletonParams::section_prominence > 0)
  std::vector<double> turning;  ///< the axis' turning angle (radians, axis_turning) on the same grid (only when SkeletonParams::section_bend > 0)
  std::vector<std::size_t> minima;  ///< grid indices of the constrictions found on this arc
};

/// Parameters of control skeleton extraction (thesis §6.3.1 defaults).
struct SkeletonParams {
  double cutoff = 8.0;          ///< f_tau: ideal low-pass cut-off, cycles per unit of f_I (eq. 6.5)
  double delta = 0.1;           ///< Delta: minimal f_I spacing of consecutive constrictions on an arc
  double min_depth = 0.05;      ///< beyond the thesis: a local minimum of the Gaussian-filtered g this far below its highest
                                ///< value within depth_window on both sides is a constriction even when g_hat >= 0 (<= 0: thesis only)
  double depth_window = 0.1;    ///< half-width (f_I) of the neighbourhood of min_depth and min_persistence
  double min_persistence = 0.0; ///< beyond the thesis: negative minima of g_hat less deep than this within depth_window are
                                ///< dropped (shallow ripples just under 0; 0 = thesis)
  double end_margin = 0.0;      ///< constrictions closer than this (f_I) to an arc end node are dropped (0 = thesis)
  int min_arc_vertices = 8;     ///< arcs with fewer regular vertices get no constriction (too short to filter)
  double samples_per_unit = 512; ///< resampling density of g on the f_I grid (samples per unit of f_I, at most #arc vertices)
  double tip_offset = 0.02;     ///< extremity / root joints sit at least this far (f_I) inside their arc, at the first contour
                                ///< whose perimeter reaches half the median of their bone (so that they lie inside the shape)
  double junction_offset = -1;  ///< beyond the thesis (<0: off, thesis): a branch joint with exactly one protrusion (all incident
                                ///< arcs but the widest) moves to that protrusion's first full cross-section this far (f_I) from the saddle
  double junction_ratio = 1.0;  ///< ... only when the protrusion's median perimeter is at most this fraction of the widest arc's
  double root_merge_radius = -1; ///< beyond the thesis (< 0: off, thesis): a root whose minimum lies within this many radii of the
                                ///< contour (perimeter / 2 pi) of the saddle its arc leads to is a cap on the body's surface, not
                                ///< a limb's tip: it joins that saddle, whose joint (at the saddle's contour barycenter) becomes the
                                ///< root; the cap's vertices join a bone leaving it (docs/skeleton.md, "Eleventh session")
  double limb_base_offset = -1; ///< beyond the thesis (<0: off, thesis): an arc from a saddle to a maximum (a protrusion) gets a
                                ///< branch joint at its base, the barycenter of its first contour this far (f_I) above the saddle
  double limb_base_min_length = 0.1; ///< ... only when the protrusion's arc spans at least this much f_I
  double limb_base_merge = -1;  ///< ... and when every arc leaving a saddle is such a protrusion and the thinnest one's median contour
                                ///< perimeter is at least this fraction of the widest one's (limbs of one pair), the saddle's joint
                                ///< moves to the base nearest to it instead of keeping its contour barycenter (< 0: never)
  double joint_merge_radius = -1; ///< beyond the thesis (< 0: off, thesis): a constriction whose contour barycenter lies within this
                                ///< many radii of its own contour (perimeter / 2 pi) of the previous joint along its arc, or of the
                                ///< arc's upper branch joint, is the same articulation and is not added (docs/skeleton.md, "Seventh session")
  double joint_merge_distance = -1; ///< beyond the thesis (< 0: off): the same rule as joint_merge_radius with a distance in fractions
                                ///< of the mesh's bounding-box diagonal instead of contour radii
  double base_merge_radius = -1; ///< beyond the thesis (< 0: off): a protrusion base (limb_base_offset) within this many radii of its
                                ///< contour of its saddle's joint duplicates it and is not added
  double perimeter_prominence = 0; ///< beyond the thesis (<= 0: off, the thesis' g minima): constrictions are instead the local
                                ///< minima of the Gaussian-filtered contour perimeter (f_tau) whose prominence reaches this
                                ///< fraction of their perimeter (Hetroy's locally shortest contour); see docs/skeleton.md
  double section_prominence = 0; ///< beyond the thesis (<= 0: off): constrictions are instead the local minima of the
                                ///< Gaussian-filtered (f_tau) girth of cross-sections perpendicular to the arc's axis
                                ///< (cross_section.h) whose prominence reaches this fraction of their girth; overrides
                                ///< perimeter_prominence; see docs/skeleton.md, "Seventh session"
  double section_taper = 0;     ///< beyond the thesis (<= 0: off), with section_prominence: also a constriction where the
                                ///< girth lies this fraction of itself below its chord over +-section_taper_window (f_I)
                                ///< (a tapering limb whose girth pauses at a joint without a local minimum; girth_minima,
                                ///< filter.h); only where sections were measured; docs/skeleton.md, "Ninth session"
  double section_taper_window = 0.1; ///< ... half-width of that chord (f_I)
  double section_bend = 0;      ///< beyond the thesis (<= 0: off), with section_prominence: also a constriction where the
                                ///< arc's axis turns by at least this many degrees over one local radius each side
                                ///< (axis_turning, cross_section.h), at least delta from every girth minimum and every other
                                ///< bend: a joint bent far has no girth minimum; docs/skeleton.md, "Twelfth session"
  double section_bend_reach = 1; ///< ... the chords' length each side, in local radii (girth / 2 pi)
  double section_open_end = 0;  ///< beyond the thesis (<= 0: off), with section_prominence: on a protrusion (saddle to
                                ///< maximum), also a constriction at the first measured section when it is a one-sided
                                ///< girth minimum of this prominence (fraction; open_end_minimum, filter.h) at least delta
                                ///< from the other constrictions: a neck whose girth stays flat until the band ends;
                                ///< docs/skeleton.md, "Twelfth session"
  int polyline_smoothing = 4;   ///< half-window (points) of the moving average applied to bone polylines (0 = raw barycenters)
  ProgressCallback progress;    ///< optional progress report
};

/// Beyond the thesis: the setting for articulated characters (limbs on a body; `reebtool skeleton --preset
/// articulated`): the defaults plus constrictions at minima of the perpendicular-section girth
/// (section_prominence 0.015), a branch joint at each protrusion's base (limb_base_offset 0), no constriction that
/// doubles the joint before it (joint_merge_radius 0.75) and a root on the body's surface moved onto its saddle
/// (root_merge_radius 1), a constriction where the limb's axis turns by 25 degrees over two radii each side
/// (section_bend, section_bend_reach: a joint bent far fills its girth minimum) and at a limb's first measured
/// section when the girth only rises beyond it (section_open_end 0.1: a neck flat down to the shoulders), and no
/// constriction within 0.07 (f_I) of an arc's end (end_margin: the tip or branch joint already there). On the
/// generated hands, humanoids and quadrupeds (seeds 1-50, in sets of 10) it reaches recall >= 90 % and precision
/// >= 80 % where the thesis measure does not, and joint counts by type agreeing in >= 9 of 10 poses in every set;
/// on scanned and sculpted meshes it keeps 194 of the thesis measure's 284 constrictions
/// (docs/skeleton.md, "Eleventh session", "Twelfth session").
inline SkeletonParams articulated_params() {
  SkeletonParams p;
  p.section_prominence = 0.015;
  p.limb_base_offset = 0;
  p.joint_merge_radius = 0.75;
  p.root_merge_radius = 1;
  p.section_bend = 25;
  p.section_bend_reach = 2;
  p.section_open_end = 0.1;
  p.end_margin = 0.07;
  return p;
}

/// The control skeleton of a mesh.
struct ControlSkeleton {
  std::vector<Joint> joints;
  std::vector<Bone> bones;
  std::vector<int> vertex_bone;       ///< #V: bone of each vertex (-1 only for vertices of faceless components)
  std::vector<Vec3> vertex_point;     ///< #V: the contour barycenter of each vertex (its skeleton point)
  std::vector<ArcSignal> signals;     ///< one per Reeb arc (index = arc id)
  int count(JointType type) const;    ///< number of joints of this type
  std::vector<int> children(int joint) const;  ///< joints whose parent is `joint`
};

/// Builds the control skeleton from the enhanced Reeb graph `graph` of `mesh`.
///
/// Reads attr::morse_f_initial (positions along arcs, SPEC §3) and, for the
/// contour measure g(v) = contour_field_sum[0][v] / (2 contour_perimeter[v])
/// (eq. 6.4), expects field 0 of the graph to be the signed curvature index.
/// Per arc, g is resampled on a uniform f_I grid, filtered (eq. 6.5-6.6) and
/// its negative minima at least `delta` apart become constriction joints.
/// Node joints: the minimum is the root, saddles are branches, maxima are
/// extremities; the nodes of an unfolded degenerate saddle (same vertex,
/// zero-length arcs) collapse into one branch joint. With limb_base_offset >= 0
/// (beyond the thesis, off by default) every long arc from a saddle to a maximum
/// also gets a branch joint at its first contour that far above the saddle
/// (docs/skeleton.md, "Sixth session"). Bones join consecutive
/// joints along each arc; the hierarchy is a breadth-first tree from each
/// component's root. Every vertex maps to the bone of its arc segment (node
/// vertices to the bone that reaches them from the root side).
/// Publishes attr::skeleton_bone. O(V log V) (FFT per arc).
/// Throws MissingAttributeError without f_I, InvalidInputError when the graph
/// does not match the mesh or has no contour field.
ControlSkeleton compute_skeleton(Mesh& mesh, const reebgraph::ReebGraph& graph,
                                 const SkeletonParams& params = {});

/// Parameters of the whole pipeline (extract_skeleton).
struct PipelineParams {
  SkeletonParams skeleton;      ///< constriction and joint parameters
  double epsilon = 0.05;        ///< feature-vertex radius of the Morse function (SPEC §3, eq. 5.5)
  bool keep_inside = true;      ///< beyond the thesis: move joints and polyline points that fall outside the shape inside (keep_inside, inside.h)
  int curvature_denoise = 0;    ///< beyond the thesis (0 = thesis, one-ring curvature): Taubin passes on a copy of the positions
                                ///< before the curvature index that feeds g is computed (denoise.h); the published attributes keep the raw curvature
  ProgressCallback progress;    ///< optional progress report of every stage
};

/// Wall-clock seconds of each stage of extract_skeleton. From 2000 vertices on
/// the curvature is computed on a second thread beside the Morse stage:
/// `curvature` is then its own time, overlapping `morse`.
struct StageTimes {
  double cap = 0, curvature = 0, morse = 0, reeb = 0, skeleton = 0;
};

/// The one-call pipeline on a mesh as loaded: caps its boundaries, computes
/// the curvature index, the Morse function of §5.2 and the enhanced Reeb graph
/// with the curvature index as contour field, then compute_skeleton. Cap
/// vertices are removed from the result: vertex_bone and vertex_point have
/// one entry per vertex of the input mesh. `mesh` is left unchanged except
/// for published properties when it was closed; when it had holes, the
/// analysis runs on a capped copy. With params.keep_inside, joints and
/// polyline points outside the (capped) surface are moved inside (inside.h).
/// With params.curvature_denoise > 0 the contour field is the curvature index
/// of a Taubin-smoothed copy (denoise.h); the published curvature is the raw one.
/// Work the skeleton does not read is skipped: the Morse stage's critical
/// point classification (MorseParams::classify = false, so attr::morse_critical
/// and morse_saddle_multiplicity are not published) and the Reeb charts
/// (ReebParams::charts = false, no attr::reeb_chart).
/// Fills `times` when given.
ControlSkeleton extract_skeleton(Mesh& mesh, const PipelineParams& params = {}, StageTimes* times = nullptr);

}  // namespace reeb::skeleton
