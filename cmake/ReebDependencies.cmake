# Third-party dependencies, all from Debian packages (scripts/install-deps.sh).

# Debian's OpenMesh exports OpenMeshCore without a namespace and without a
# version file. Imported targets' include directories are treated as system
# headers, so OpenMesh's own warnings do not leak into ours.
find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(FFTW3 REQUIRED)
find_package(SQLite3)
find_package(PNG)
find_package(nlohmann_json 3 QUIET)
find_package(CLI11 QUIET)

# One interface target through which every module gets OpenMesh.
add_library(reeb_openmesh INTERFACE)
add_library(reeb::openmesh ALIAS reeb_openmesh)
set_target_properties(reeb_openmesh PROPERTIES EXPORT_NAME openmesh)
target_link_libraries(reeb_openmesh INTERFACE OpenMeshCore)
# M_PI and friends from <cmath> under strict C++17.
target_compile_definitions(reeb_openmesh INTERFACE _USE_MATH_DEFINES)
install(TARGETS reeb_openmesh EXPORT reebTargets)

set(REEB_WARNINGS -Wall -Wextra -Wpedantic)
# GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's
# PropertyT<Vec3d>::push_back (inlined from add_vertex) in every file that
# adds vertices; it is not in our code, so it is silenced once here instead of
# with pragmas file by file.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND REEB_WARNINGS -Wno-maybe-uninitialized)
endif()
