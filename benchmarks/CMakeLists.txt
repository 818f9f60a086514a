# Benchmark programs (Release). Each bench_<name>.cpp is one program; they
# report time and peak memory per stage on meshes of growing size.
# support/: timers, medians and peak memory shared by every program (mesh
# fixtures come from reeb::shapes, reeb/shapes/primitives.h).
add_library(reeb_bench_support STATIC support/bench_support.cpp support/bench_support.h)
target_include_directories(reeb_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_options(reeb_bench_support PRIVATE ${REEB_WARNINGS})

file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${REEB_WARNINGS})
  target_link_libraries(${name} PRIVATE reeb_bench_support)
  foreach(m mesh shapes geodesics morse reebgraph skeleton render segmentation retrieval dynamic)
    if(TARGET reeb_${m})
      target_link_libraries(${name} PRIVATE reeb::${m})
    endif()
  endforeach()
  if(nlohmann_json_FOUND)
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
endforeach()
# bench_pipeline --cli-heap prepares malloc as `reebtool skeleton` does: the
# app's own source file, compiled in (the libraries never tune the heap).
target_sources(bench_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../apps/reebtool/heap.cpp)
target_include_directories(bench_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../apps/reebtool)

# Peer comparison (CGAL, GPL): a separate program, built only on request and
# only when Debian's libcgal-dev is found. Never linked into the libraries.
option(REEB_BUILD_PEERS "Build the CGAL peer comparison program" OFF)
if(REEB_BUILD_PEERS)
  find_package(CGAL QUIET)
  if(CGAL_FOUND)
    add_executable(cgal_peer peers/cgal_peer.cpp)
    target_link_libraries(cgal_peer PRIVATE CGAL::CGAL Eigen3::Eigen)
    target_compile_definitions(cgal_peer PRIVATE CGAL_EIGEN3_ENABLED)
  else()
    message(STATUS "CGAL not found: the peer comparison is disabled (apt-get install libcgal-dev)")
  endif()
endif()
