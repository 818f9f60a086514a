#pragma once
/// \file
/// Motion segmentation of animated meshes (thesis §8.3, SPEC.md §7): the
/// quadratic edge-length deviation L_d (eq. 8.2), elastic contours (the
/// constriction machinery of §6.2.2 applied to L_d, maxima instead of minima),
/// topological boundaries at saddles, and the segmentation abstract graph read
/// as a kinematic skeleton (critical and elastic nodes, one edge per segment).

#include <cstddef>
#include <string>
#include <vector>

#include "reeb/dynamic/animation.h"
#include "reeb/mesh/mesh.h"
#include "reeb/mesh/progress.h"
#include "reeb/reebgraph/reeb_graph.h"
#include "reeb/skeleton/filter.h"

namespace reeb::dynamic {

/// Quadratic edge-length deviation of thesis eq. 8.2 for every vertex v of `mesh`:
///   L_d(v) = sum_{t=0}^{T-2} sum_{v_i in Lk(v)} (d_t(v, v_i) - d_{t+1}(v, v_i))^2 / |Lk(v)|,
/// with d_t the Euclidean length in frame t (`frames[t][v]`, one position per
/// vertex of `mesh`, T = frames.size()). Zero for rigid motions; isolated
/// vertices get 0. Reads connectivity only. O(V * T) (one pass over the edges
/// per frame pair, on flat arrays). Throws InvalidInputError when a frame has
/// the wrong size or a non-finite coordinate.
std::vector<double> edge_length_deviation(const Mesh& mesh, const std::vector<std::vector<Vec3>>& frames);

/// Parameters of analyze_motion (thesis defaults where the thesis gives one).
struct MotionParams {
  double epsilon = 0.05;          ///< feature-vertex radius of the Morse function (eq. 5.5)
  double cutoff = 8.0;            ///< f_tau: ideal low-pass cut-off, cycles per unit of f_I (eq. 6.5)
  double delta = 0.1;             ///< Delta: minimal f_I spacing of elastic contours on one arc
  /// An elastic contour needs a filtered measure of at least this fraction of the
  /// largest filtered measure of the whole mesh (not in the thesis: L_d >= 0 has
  /// no sign to threshold, unlike the curvature index; see docs/dynamic.md).
  double min_relative = 0.01;
  /// Per-arc scale (not in the thesis): when > 0, an arc's threshold is
  /// max(floor_relative * G, min(min_relative * G, arc_relative * A)), G the mesh's and A the arc's
  /// largest filtered measure, so that a small joint (a finger) is judged on its own arc's scale.
  /// 0 = the global threshold min_relative * G alone.
  double arc_relative = 0.1;
  double floor_relative = 0.001;  ///< lowest threshold with arc_relative, fraction of the mesh's largest measure
  /// Scale-free threshold (twelfth session, default 1 since the thirteenth; 0 = off): an arc's threshold is
  /// multiplied by min(1, (r_A / r_G)^p), p = threshold_radius_power, r_A the contour radius at the arc's largest
  /// measure away from its saddle ends (more than delta from them) and r_G the contour radius at the mesh's largest
  /// measure (L_d grows with a limb's thickness for one bend angle). The lower threshold only admits maxima; bands,
  /// merges and saddle ends keep the unscaled one. A maximum only the lower threshold admits also needs a fitted node
  /// and, between its band's first and last maximum, an unfiltered measure of at least floor_relative * G (a filter
  /// lobe on a rigid part has none; unfiltered_support asks that of every band).
  double threshold_radius_power = 1;
  /// Two consecutive maxima of one arc whose filtered measure never falls below merge_ratio times the
  /// smaller of the two between them bound one elastic band, whose elastic contour is taken at their
  /// midpoint (in f_I). 0 = every maximum is an elastic contour (thesis literal). Not in the thesis:
  /// linear blend skinning deforms most at both ends of the blend zone (docs/dynamic.md).
  double merge_ratio = 0.1;
  /// Largest f_I span of one merged band (first to last maximum); 0 = unbounded. Keeps two neighbouring
  /// joints (a finger's PIP and DIP) apart while the two peaks of one blend zone still merge.
  double merge_span = 0.15;
  /// Merged bands stay above the threshold (eleventh session, not in the thesis; default): two consecutive maxima
  /// merge (merge_ratio) only when the filtered measure between them also stays at or above the arc's threshold,
  /// i.e. one band is one connected run of elastic contours. A small maximum at a joint that bends little (a
  /// finger's PIP), separated from the next joint's larger peak by a dip below the threshold, was merged into
  /// that peak's band (the dip was above merge_ratio times the smaller maximum) and the joint had no node.
  /// Two bands split by this rule alone whose nodes then fit one point (one joint's two blend peaks, ĝ below
  /// the threshold at the joint) are fitted again from their union band, as the merged band was.
  bool merge_above_threshold = true;
  /// Node position: false = barycenter of the elastic contour (thesis); true = centroid of L_d
  /// (times vertex area) over the band of f_I within `band` of the elastic contour(s), grown over the
  /// surface from the contour and kept within 3 contour radii of its barycenter (not in the thesis:
  /// contours pass through mesh vertices only, and a joint deep inside the body is on no contour's
  /// axis; see docs/dynamic.md).
  bool weighted_position = true;
  /// Node position refined by the motion itself: the point that the two sides of the elastic band
  /// (f_I within `band` below / above it, same surface neighbourhood) both carry along in every frame,
  /// from a rigid (Kabsch) fit of each side per frame, least squares over the frames (a hinge's axis:
  /// the point nearest the position above). Not in the thesis (docs/dynamic.md); falls back to the
  /// position above when a side has fewer than 4 vertices or the fit leaves the neighbourhood.
  bool joint_fit = true;
  double band = 0.03;             ///< f_I half-width of that band beyond the elastic contour(s)
  /// Fraction of each side's vertices, lowest L_d first, that the rigid fits use (1 = all).
  double fit_rigid_fraction = 1.0;
  /// Trimmed sides of arc-end nodes (ninth session, not in the thesis; opt-in): each side of the joint fit is
  /// first fitted whole (Kabsch per frame), then keeps this fraction of its vertices, those that fit carries
  /// best (smallest squared residual summed over the frames), for the final fits. A blended vertex follows a
  /// mix of the body's and the limb's motions, and the best rigid motion of a side holding the limb's blend
  /// turns about a point displaced into the limb. 1 = off (measured in docs/dynamic.md: not the default).
  double end_trim_fraction = 1.0;
  /// Arc-end nodes of one saddle that are one joint (within the smaller contour radius): keep the position of
  /// the node on a limb's arc (saddle to extremity) over one on an arc between two saddles (body), instead of
  /// the larger measure alone (ninth session; default since the tenth, docs/dynamic.md). Two front legs meeting
  /// the body at one saddle between them: the chest arc's end node took the right hip's place.
  bool end_merge_prefer_limb = true;
  /// Blend-aware arc-end nodes (eleventh session, not in the thesis; opt-in): after the two-side fit, the node's
  /// position across the fitted rotation axis is the instantaneous rotation centre of the limb arc's band vertices
  /// seen from the body side (each vertex's displacement in the body side's frame is a scaled chord of the relative
  /// rotation, whatever its skinning weights), its position along the axis the fit's. The two-side fit's limb side
  /// holds the blend zone and turns about a point displaced into the limb (the quadruped's front hips sat low).
  bool end_blend_fit = false;
  /// Arc-end nodes at a saddle shared by two or more limb arcs (twelfth session, not in the thesis; opt-in): the
  /// fit's prior (which alone places the node along a hinge's axis) is the first contour's barycenter projected
  /// onto the limb's axis, the line through the barycenters of the limb's contours 1, 2 and 3 x
  /// `end_axis_step` (f_I) past the band. At a shared saddle the first contour is a lobe of the saddle's
  /// figure-of-eight, its barycenter pulled towards the other limb (the quadruped's front hips sat 1.8 % of the
  /// diagonal inwards along their hinge axis). 0 = off.
  double end_axis_step = 0;
  /// Arc-end (limb-body) nodes take their contour's barycenter as the fit's prior, i.e. as the point
  /// chosen along a hinge axis, instead of the L_d centroid of the band.
  bool end_barycenter_prior = true;
  /// Re-centred fits of interior nodes (not in the thesis; sixth session): the fitted point's level
  /// (f_I of the arc's vertex nearest to it) becomes the middle of a new band of half-width `band`,
  /// whose two sides are fitted again, up to this many times (0 = off). Linear blend skinning
  /// deforms most on both sides of a joint, not at it, so a band at one deformation peak has both
  /// sides on the same side of the joint (or in two overlapping blend zones); a band centred on the
  /// joint has one side in each bone's part of the blend.
  int refit_iterations = 1;
  /// A re-centred fit replaces the previous one only when the two sides carry its point along better
  /// (smaller mean squared mismatch per unit of rotation difference).
  bool refit_keep_better = true;
  /// Interior nodes within two band widths of a saddle end: in the first fit, the side towards the
  /// saddle may take vertices of other arcs (the body beyond the saddle), within the neighbourhood
  /// radius, and the prior is the contour's barycenter (as for arc-end nodes, end_barycenter_prior).
  bool open_saddle_sides = true;
  /// Two consecutive nodes of an arc that fit the same point become one node; its cut (elastic contour)
  /// is the contour of the arc vertex nearest to the merged point, between the two contours (seventh
  /// session), instead of the contour midway between them in arc order (false).
  bool merge_cut_at_point = true;
  /// Saddle-side fit (eighth session, not in the thesis): an interior node whose band lies within
  /// `saddle_side_reach` (f_I) of a saddle end of its arc (a finger's MCP, whose L_d peak lies on the
  /// finger above the joint inside the palm) is fitted again with the band from the saddle's level to
  /// the node's far edge, the side beyond the saddle taking the body (other arcs), each side's most rigid
  /// `saddle_side_rigid_fraction`. 0 = off; 1 = only when the first fit fell back; 2 = also when it did
  /// not, kept when its misfit is smaller (default since the twelfth session: with the generator's
  /// skinning fixed no common match of poses 1-9 is farther than with 1, and the hand gains two joints;
  /// docs/dynamic.md).
  int saddle_side_fit = 2;
  double saddle_side_reach = 0.2;
  double saddle_side_rigid_fraction = 0.25;  ///< fraction of each side (lowest L_d) the saddle-side fit takes
  /// Saddle-side fits split by rigid motion (twelfth session, second round; not in the thesis, after its §8.3:
  /// elastic boundaries separate nearly rigid portions): the saddle-side fit is also tried with its limb side cut
  /// down to the vertices that one rigid motion other than the body side's carries (two-motion assignment: each
  /// vertex goes to the body side's rigid motion or to the motion fitted on the vertices it does not carry, four
  /// rounds), each side then its most rigid `saddle_side_rigid_fraction`; the variant with the lower misfit is
  /// kept. A limb arc's first contours still run over the body next to the saddle (the thumb's arc holds the palm's
  /// thenar side, which moves with the palm): the lowest-L_d quarter of the limb side was palm, and the two sides
  /// moved as one body or the fit mixed the palm's and the metacarpal's motions.
  bool saddle_side_split = true;
  /// Saddle-side fit of arc-end nodes (thirteenth session, not in the thesis; with saddle_side_fit > 0): an arc-end
  /// node of a saddle-end band (not a limb root's, end_reach) is fitted again with the band from the saddle's level to
  /// where the filtered measure falls below the arc's threshold, plus `band` (that level within saddle_side_reach of
  /// the saddle), each side's most rigid saddle_side_rigid_fraction, with the saddle_side_split variant, the fitted
  /// point within 3 contour radii of the end contour's barycenter (as the first fit's). Kept (mode 1:
  /// only when the first fit fell back) when its misfit is lower and its body side moves less (mean squared
  /// displacement over the frames) than the first fit's. A hip's blend zone reaches from the saddle well up the thigh,
  /// so the first fit's limb side lay in it; the body next to a saddle can lie in another limb's blend (the belly
  /// between a quadruped's hind legs moves with the other leg), hence the body-motion test.
  bool end_saddle_side_fit = true;
  /// Every band needs unfiltered support (thirteenth session; before, only the bands threshold_radius_power alone
  /// admits): the unfiltered measure between its first and last maximum reaches floor_relative of the mesh's largest
  /// filtered measure somewhere, otherwise the band is a filter lobe (the low-pass filter rings beyond a strong band;
  /// on a rigid part next to it the unfiltered measure is 0) and gives no elastic contour; nor does it keep a saddle
  /// end within delta from being one.
  bool unfiltered_support = true;
  /// Two consecutive nodes of an arc that fit one point (merged): when one fit's misfit is below merge_prefer_fit
  /// times the other's, the merged node takes that fit's point instead of the midpoint (twelfth session, second
  /// round; 0 = always the midpoint). In [0, 1].
  double merge_prefer_fit = 0.03;
  /// Maxima of the filtered measure at the saddle end of an arc (where the arc's band is cut by the
  /// topological boundary, so no interior maximum exists) are elastic contours too: the end value must be
  /// at least the threshold, the largest within `delta` of the end, and at least 1 / end_drop times the
  /// value `delta` away (not in the thesis: limb-body joints, docs/dynamic.md). 0 = off. 0.6 since the twelfth
  /// session (0.5 before: the quadruped's hind hips whose measure falls by 40-50 % within delta were missed).
  double end_drop = 0.6;
  /// Saddle ends' fall measured at the deepest sample within delta of the end (the end sample the largest up to it)
  /// instead of at delta itself (thirteenth session; opt-in since its third round: with end_limb_level it finds no
  /// joint of its own on poses 1-45 and adds spurious nodes). A quadruped's hind hip whose band ends 0.06 f_I below
  /// the saddle, the knee's blend zone rising from there, failed the test at delta (end_limb_level admits it now).
  /// An end only this admits also needs a fitted node (two sides rotating relative to each other), as
  /// threshold_radius_power's weak maxima do.
  bool end_drop_deepest = false;
  /// Saddle ends of a limb's arc (saddle to extremity) admitted by their level alone (thirteenth session, second round,
  /// default; not in the thesis): an end whose filtered measure is at least the threshold but that fails end_drop's
  /// shape tests (not the largest within delta, no fall, a maximum within delta: the next joint's blend rising from
  /// the end) is an elastic contour too, when the unfiltered measure within `band` of the end reaches floor_relative
  /// of the largest (with unfiltered_support) and its node is fitted; the node is dropped when it fits an interior
  /// node's point (within the smaller contour radius). A humanoid shoulder bending 16 degrees next to an elbow bending
  /// 50: the elbow's peak lies 0.074 f_I up the arm, the measure rises all the way to it; alone the shoulder's end
  /// passes the end rule, with the elbow its level (6 % of the largest; 0 with the elbow alone) is all that is left.
  bool end_limb_level = true;
  /// Limb roots (tenth session, not in the thesis): on a limb's arc (saddle to extremity), the maximum of the
  /// filtered measure nearest the saddle end, when it lies within end_reach (f_I) of it and the measure rises
  /// all the way from the end to it (one bump cut by the saddle), also gives the limb-body joint an elastic
  /// contour at the saddle end (an arc-end node, placed as those are); the maximum keeps its own node unless the
  /// two fit one point (within the smaller contour radius: then the arc-end node is dropped). A shoulder inside
  /// the torso: the blend zone's peak lies a little way up the arm, the end rule above rejects the end, the
  /// interior node's fit lands up the arm or merges with the elbow's. 0 = off (the default again since the
  /// thirteenth session's third round: with end_limb_level it finds no joint of its own on poses 1-45 and adds
  /// spurious nodes; 0.07 from the twelfth session; in the tenth the maximum's node was replaced, which lost an elbow).
  double end_reach = 0;
  /// Face labels from the exact Reeb charts (reebgraph::compute_reeb_charts: a face takes the arc of
  /// its largest piece) instead of the whole-face rule of ReebGraph::face_chart.
  bool exact_charts = true;
  int min_arc_vertices = 8;       ///< arcs with fewer regular vertices get no elastic contour
  double samples_per_unit = 512;  ///< resampling density of the measure on the f_I grid
  ProgressCallback progress;      ///< optional progress report of every stage
};

/// Kind of a node of the kinematic skeleton.
enum class NodeType : int {
  critical = 0,  ///< a critical point of f (minimum, maximum, saddle): barycenter of its contour
  elastic = 1,   ///< an elastic contour (maximum of the filtered L_d measure): barycenter of the contour
};

/// "critical", "elastic".
const char* node_type_name(NodeType type);

/// A node of the segmentation abstract graph / kinematic skeleton.
struct Node {
  int id = -1;
  NodeType type = NodeType::critical;
  Vec3 position{0, 0, 0};   ///< first frame: contour barycenter, or the L_d centroid (MotionParams::weighted_position)
  int vertex = -1;          ///< vertex of `Animation::mesh` whose contour defines the node
  int arc = -1;             ///< elastic: its Reeb arc; critical: -1
  int component = 0;        ///< mesh component
  double f_initial = 0;     ///< f_I at the node (position along the graph)
  double measure = 0;       ///< elastic: filtered length-weighted mean of L_d on the contour; critical: 0
  bool arc_end = false;     ///< elastic: found at the saddle end of its arc (MotionParams::end_drop)
  bool fitted = false;      ///< elastic: position from the joint fit (false: the fit fell back, or is off)
  Vec3 contour_barycenter{0, 0, 0};  ///< barycenter of the node's contour (= position unless weighted)
  /// critical: "minimum", "maximum", "saddle" (an unfolded degenerate saddle is one node); elastic: "elastic".
  std::string critical;
};

/// An edge of the kinematic skeleton: one surface segment between two boundaries.
struct Edge {
  int id = -1;              ///< = the segment label of its faces
  int from = -1, to = -1;   ///< node ids (from is the lower end in f)
  int arc = -1;             ///< the Reeb arc the segment lies on
  std::size_t faces = 0;    ///< original faces labelled with this segment
};

/// The per-arc signals, kept for plots and tests.
struct ElasticSignal {
  int arc = -1;
  skeleton::UniformSignal g;      ///< length-weighted mean of L_d on the contours, on a uniform f_I grid
  skeleton::UniformSignal g_hat;  ///< its low-pass filtered version (eq. 6.5-6.6)
  std::vector<std::size_t> maxima;  ///< grid indices of the elastic contours found on this arc
};

/// CPU-independent wall-clock seconds of each stage of analyze_motion.
struct MotionTimes {
  double deviation = 0, morse = 0, reeb = 0, elastic = 0, segments = 0;
  double total() const { return deviation + morse + reeb + elastic + segments; }
};

/// Result of analyze_motion.
struct MotionSegmentation {
  std::vector<double> deviation;      ///< #V of Animation::mesh: L_d (eq. 8.2)
  double deviation_min = 0;           ///< range of L_d over the original vertices
  double deviation_max = 0;
  std::vector<Node> nodes;            ///< critical nodes first, then elastic nodes
  std::vector<Edge> edges;            ///< one per segment
  std::vector<int> face_segment;      ///< #F of a frame as given (cap faces dropped): edge id of each face
  int components = 0;                 ///< connected face regions delimited by the boundaries (= edges when consistent)
  std::vector<ElasticSignal> signals; ///< one per Reeb arc (index = arc id)
  reebgraph::ReebGraph graph;         ///< the enhanced Reeb graph of the first frame, L_d as contour field 0
  MotionTimes times;
  int count(NodeType type) const;     ///< number of nodes of this type
};

/// Motion analysis of thesis §8.3 on `anim`:
/// 1. L_d per vertex (edge_length_deviation).
/// 2. Morse function of the first frame (§5.2, no curvature term) and its
///    enhanced Reeb graph with L_d as contour field: the contour measure
///    g(v) = contour_field_sum[0][v] / (2 P(v)), the length-weighted mean of L_d
///    on v's contour (eq. 6.4 with L_d for the curvature index). Computed once.
/// 3. Elastic boundaries: per arc, g on a uniform f_I grid, low-pass filtered
///    (skeleton::LowPassFilter, f_tau), and its interior local maxima at least
///    `delta` apart and at least `min_relative` of the largest filtered value;
///    with end_drop > 0 also maxima at a saddle end of an arc (limb-body joints).
///    Node positions: contour barycenter, L_d centroid of the band, or the
///    rigid-fit joint centre of the band's two sides (weighted_position, joint_fit).
/// 4. Topological boundaries: the contours of the saddles.
/// 5. Segments: the faces are split along the boundary contours (their polygon
///    edges) into connected regions; each region is the piece of one arc
///    between two consecutive boundaries, i.e. one edge of the kinematic
///    skeleton between its two nodes (critical nodes at the barycenters of the
///    critical contours, elastic nodes at the barycenters of the elastic ones).
/// Publishes on anim.mesh attr::morse_* (Morse function), attr::reeb_* (graph),
/// attr::motion_deviation and attr::motion_segment (cap faces: -1).
/// O(V * T + V log V) (+ O(band vertices * T) per elastic node for the joint fit). Throws InvalidInputError on an animation with fewer
/// than 2 frames, inconsistent frame sizes or bad parameters.
MotionSegmentation analyze_motion(Animation& anim, const MotionParams& params = {});

}  // namespace reeb::dynamic
