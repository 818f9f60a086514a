# Third-party dependencies, all from Debian packages (scripts/install-deps.sh).

# Debian's OpenMesh exports OpenMeshCore without a namespace and without a
# version file. Imported targets' include directories are treated as system
# headers, so OpenMesh's own warnings do not leak into ours.
find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# FFTW, SQLite, libpng and zlib are linked from their static archives when
# Debian's -dev packages ship them (they do): each shared library costs a cold
# `reebtool` process ~0.3-0.5 ms of loading, relocation and page faults, and
# the four together ~1.4 ms CPU of a 10 ms `--version` (docs/skeleton.md,
# speed). OpenMesh and libstdc++ stay shared (Debian has no static OpenMesh,
# and it needs the shared libstdc++). Without the archives this falls back to
# the shared libraries. Takes effect in a fresh build directory.
option(REEB_STATIC_THIRD_PARTY "Link FFTW, SQLite, libpng and zlib statically when their .a exist" ON)
if(REEB_STATIC_THIRD_PARTY AND NOT REEB_SANITIZE)
  set(reeb_saved_suffixes ${CMAKE_FIND_LIBRARY_SUFFIXES})
  set(CMAKE_FIND_LIBRARY_SUFFIXES ${CMAKE_STATIC_LIBRARY_SUFFIX} ${CMAKE_FIND_LIBRARY_SUFFIXES})
endif()
find_package(FFTW3 REQUIRED)
find_package(SQLite3)
find_package(PNG)
if(REEB_STATIC_THIRD_PARTY AND NOT REEB_SANITIZE)
  set(CMAKE_FIND_LIBRARY_SUFFIXES ${reeb_saved_suffixes})
  # What the archives need that their shared versions carried themselves.
  find_package(Threads REQUIRED)
  if(FFTW3_LIBRARY MATCHES "\\${CMAKE_STATIC_LIBRARY_SUFFIX}$")
    set_property(TARGET FFTW3::fftw3 APPEND PROPERTY INTERFACE_LINK_LIBRARIES m)
  endif()
  if(TARGET SQLite::SQLite3 AND SQLite3_LIBRARY MATCHES "\\${CMAKE_STATIC_LIBRARY_SUFFIX}$")
    set_property(TARGET SQLite::SQLite3 APPEND PROPERTY
      INTERFACE_LINK_LIBRARIES m ${CMAKE_DL_LIBS} Threads::Threads)
  endif()
endif()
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
