#pragma once
/// \file
/// Small closed or open meshes built directly from their vertex and face
/// lists (no polygonization), with exactly known topology: the fixtures of
/// the tests and the sized inputs of the benchmarks. Every builder is
/// deterministic and outward oriented.

#include "reeb/mesh/mesh.h"

namespace reeb::shapes {

/// Regular tetrahedron with vertices (±1, ±1, ±1) of even parity. 4 vertices, 4 faces.
Mesh tetrahedron();

/// Unit cube [0, 1]^3, each square split into two triangles. 8 vertices, 12 faces.
Mesh cube();

/// Icosahedron subdivided `levels` times (each face into four, new vertices
/// projected on the sphere), scaled by `radius` and moved to `center`.
/// 10·4^levels + 2 vertices, 20·4^levels faces. O(faces log faces).
Mesh icosphere(int levels, double radius = 1.0, const Vec3& center = Vec3(0, 0, 0));

/// Parametric torus (major radius R, minor radius r) on an nu × nv grid of
/// (u, v), each quad split into two triangles. nu·nv vertices, 2·nu·nv faces,
/// genus 1. Throws InvalidInputError when nu or nv < 3.
Mesh uv_torus(double R, double r, int nu, int nv);

/// Open nx × ny grid over [0, w] × [0, h] in the plane z = 0; `skew` shifts
/// every other row by skew·w/(nx − 1) so that triangles get an obtuse angle
/// (skew = 0: right isosceles triangles). Throws InvalidInputError when nx or
/// ny < 2.
Mesh grid(int nx, int ny, double w = 1.0, double h = 1.0, double skew = 0.0);

/// Icosphere(levels) with one smooth protrusion per arm along `arms` spiral
/// directions: |p| = 1 + 1.5·Σ max(0, p·d)^12. A star whose arm tips are the
/// geodesic extremities.
Mesh star_sphere(int levels, int arms);

}  // namespace reeb::shapes
