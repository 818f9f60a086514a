#pragma once
/// \file
/// The one mesh type of the project: an OpenMesh triangle mesh with
/// double-precision points (STYLE.md rule 12).

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

namespace reeb {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  // Status flags let repairs delete elements and garbage-collect.
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};

/// Triangle mesh with double-precision points, shared by every module.
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

using Vec3 = OpenMesh::Vec3d;
using VertexHandle = OpenMesh::VertexHandle;
using FaceHandle = OpenMesh::FaceHandle;
using EdgeHandle = OpenMesh::EdgeHandle;
using HalfedgeHandle = OpenMesh::HalfedgeHandle;

}  // namespace reeb
