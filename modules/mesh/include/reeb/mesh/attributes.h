#pragma once
/// \file
/// The attribute registry (STYLE.md rule 6): every named OpenMesh property
/// that crosses a module boundary is declared here, once, with its type.
///
/// Names are "<module>:<quantity>". A lookup matches name *and* type.
/// Producers publish with `publish()` (get-or-make), consumers `require()`
/// (throws MissingAttributeError when absent), and scratch data uses scoped
/// `OpenMesh::VProp<T>(init, mesh)` temporaries instead. Property managers
/// returned here refer to the mesh's property; pass them by reference.

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include <cstdint>
#include <string>

#include "reeb/mesh/errors.h"
#include "reeb/mesh/mesh.h"

namespace reeb {

template <class Handle, class T>
struct Attribute {
  using handle_type = Handle;
  using value_type = T;
  const char* name;
};

template <class T>
using VertexAttribute = Attribute<OpenMesh::VertexHandle, T>;
template <class T>
using FaceAttribute = Attribute<OpenMesh::FaceHandle, T>;
template <class T>
using EdgeAttribute = Attribute<OpenMesh::EdgeHandle, T>;

template <class Handle, class T>
using AttributeManager = OpenMesh::PropertyManager<typename OpenMesh::PropHandle<Handle>::template type<T>>;

/// True when the mesh has the property with this name and type.
template <class Handle, class T>
bool has(const Mesh& mesh, const Attribute<Handle, T>& attr) {
  return OpenMesh::hasProperty<Handle, T>(mesh, attr.name);
}

/// Get-or-make: for producers. The property is persistent (written to .om).
template <class Handle, class T>
AttributeManager<Handle, T> publish(Mesh& mesh, const Attribute<Handle, T>& attr) {
  auto prop = OpenMesh::getOrMakeProperty<Handle, T>(mesh, attr.name);
  prop.set_persistent(true);
  return prop;
}

/// For consumers: throws MissingAttributeError when the producer has not run.
template <class Handle, class T>
AttributeManager<Handle, T> require(Mesh& mesh, const Attribute<Handle, T>& attr) {
  if (!has(mesh, attr))
    throw MissingAttributeError(std::string("mesh has no property '") + attr.name +
                                "' of the expected type (run its producer first)");
  return OpenMesh::getProperty<Handle, T>(mesh, attr.name);
}

/// Removes the property when present.
template <class Handle, class T>
void remove(Mesh& mesh, const Attribute<Handle, T>& attr) {
  if (!has(mesh, attr)) return;
  typename OpenMesh::PropHandle<Handle>::template type<T> ph;
  if (mesh.get_property_handle(ph, attr.name)) mesh.remove_property(ph);
}

namespace attr {

// ---- mesh ------------------------------------------------------------------
/// Signed mean curvature H (positive on convex regions, sign from the outward normal).
inline constexpr VertexAttribute<double> mean_curvature{"mesh:mean_curvature"};
/// Angle-defect Gaussian curvature K, per unit area.
inline constexpr VertexAttribute<double> gaussian_curvature{"mesh:gaussian_curvature"};
/// Meyer et al. mixed Voronoi area.
inline constexpr VertexAttribute<double> mixed_area{"mesh:mixed_area"};
/// Principal curvatures k1 >= k2.
inline constexpr VertexAttribute<double> k1{"mesh:k1"};
inline constexpr VertexAttribute<double> k2{"mesh:k2"};
/// Curvature index (2/pi) atan(H / sqrt(H^2 - K)) in [-1, 1] (thesis eq. 6.1).
inline constexpr VertexAttribute<double> curvature_index{"mesh:curvature_index"};
/// Connected component id of each vertex / face (0-based).
inline constexpr VertexAttribute<int> vertex_component{"mesh:vertex_component"};
inline constexpr FaceAttribute<int> face_component{"mesh:face_component"};
/// Capped mesh -> original mesh: index of the original vertex / face, -1 for cap elements.
inline constexpr VertexAttribute<int> original_vertex{"mesh:original_vertex"};
inline constexpr FaceAttribute<int> original_face{"mesh:original_face"};

// ---- shapes ----------------------------------------------------------------
/// Generated shapes: id of the body part that produced each face (index into GroundTruth::part_names).
inline constexpr FaceAttribute<int> shape_part{"shapes:part"};

// ---- morse -----------------------------------------------------------------
/// Initial function f_I = 1 - normalized geodesic distance to the nearest feature (eq. 5.6-5.7).
inline constexpr VertexAttribute<double> morse_f_initial{"morse:f_initial"};
/// Final injective Morse function f = visit rank / #V after the flood of Algorithm 1.
inline constexpr VertexAttribute<double> morse_f{"morse:f"};
/// Visit rank of the flood (0-based, a permutation of the vertices); sweep order of the Reeb graph.
inline constexpr VertexAttribute<int> morse_order{"morse:order"};
/// Critical type of f: 0 regular, 1 minimum, 2 maximum, 3 saddle (see reeb::morse::CriticalType).
inline constexpr VertexAttribute<int> morse_critical{"morse:critical"};
/// Saddle multiplicity of f (number of simple saddles it unfolds into; 0 for non-saddles).
inline constexpr VertexAttribute<int> morse_saddle_multiplicity{"morse:saddle_multiplicity"};
/// Feature vertex flag (eq. 5.5).
inline constexpr VertexAttribute<bool> morse_feature{"morse:feature"};

// ---- reebgraph -------------------------------------------------------------
/// Arc of each regular vertex (-1 for node vertices).
inline constexpr VertexAttribute<int> reeb_arc{"reebgraph:arc"};
/// Node of each critical vertex (-1 for regular vertices; the first node of an unfolded saddle).
inline constexpr VertexAttribute<int> reeb_node{"reebgraph:node"};
/// Reeb chart of each face.
inline constexpr FaceAttribute<int> reeb_chart{"reebgraph:chart"};

// ---- skeleton --------------------------------------------------------------
/// Bone of each vertex.
inline constexpr VertexAttribute<int> skeleton_bone{"skeleton:bone"};

// ---- segmentation ----------------------------------------------------------
/// Node of the simplified segmentation abstract graph of each face (§8.2.2).
inline constexpr FaceAttribute<int> segment_node{"segmentation:node"};
/// Segment of each face at the coarsest / finest level of the hierarchy (§8.2.3).
/// Every level k is also published as "segmentation:level_<k>" (int, coarsest = 0).
inline constexpr FaceAttribute<int> segment_coarsest{"segmentation:coarsest"};
inline constexpr FaceAttribute<int> segment_finest{"segmentation:finest"};

// ---- dynamic ---------------------------------------------------------------
/// Quadratic edge-length deviation L_d of an animation (thesis eq. 8.2), on the first frame.
inline constexpr VertexAttribute<double> motion_deviation{"dynamic:deviation"};
/// Motion segment of each face (edge id of the kinematic skeleton; -1 for cap faces).
inline constexpr FaceAttribute<int> motion_segment{"dynamic:segment"};

}  // namespace attr
}  // namespace reeb
