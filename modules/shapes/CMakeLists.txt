reeb_add_module(shapes DEPENDS mesh)
# OpenMesh's PropertyT<Vec3d>::push_back() copies a default-constructed
# (deliberately uninitialised) vector; GCC 12 flags it where add_vertex is inlined.
target_compile_options(reeb_shapes PRIVATE -Wno-maybe-uninitialized)
