cmake_minimum_required(VERSION 3.16)
project(reeb VERSION 0.1.0 LANGUAGES CXX)

# reebtool: Reeb graph based shape analysis (Tierny 2008), as a set of static
# libraries (reeb::<module>) and one command-line program.

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REEB_BUILD_TESTS "Build the unit tests" ON)
option(REEB_BUILD_APPS "Build the reebtool program" ON)
option(REEB_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(REEB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(REEB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(ReebDependencies)
include(ReebModule)

add_subdirectory(modules)
if(REEB_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(REEB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REEB_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# --- install / export: find_package(reeb) gives reeb::<module> ---------------
include(CMakePackageConfigHelpers)
set(REEB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/reeb)
install(EXPORT reebTargets NAMESPACE reeb:: DESTINATION ${REEB_CMAKE_DIR})
configure_package_config_file(cmake/reebConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/reebConfig.cmake INSTALL_DESTINATION ${REEB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/reebConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/reebConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/reebConfigVersion.cmake
  cmake/FindFFTW3.cmake
  DESTINATION ${REEB_CMAKE_DIR})
