# Unit and integration tests: Catch2 v2 under ctest. One folder per module
# (tests/<module>/CMakeLists.txt calling reeb_add_test). Tests tagged [slow]
# are left out of the default run (REEB_TEST_SPEC); `make test-full` runs them.
# Hidden tests ([.]) record known failures; no ctest run includes them (Catch2
# includes hidden tests that match a non-empty spec, hence the ~[.]).
find_package(Catch2 2 REQUIRED)
include(Catch)

set(REEB_TEST_SPEC "~[slow]~[.]" CACHE STRING "Catch2 test spec used when discovering tests")
get_filename_component(REEB_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(reeb_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(reeb_catch_main PUBLIC Catch2::Catch2)

add_library(reeb_test_support STATIC support/test_support.cpp support/test_support.h)
target_include_directories(reeb_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(reeb_test_support PUBLIC reeb::mesh reeb::shapes Catch2::Catch2)
target_compile_definitions(reeb_test_support PUBLIC
  REEB_SHARED_DATA="${REEB_SHARED_DATA}"
  REEB_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  REEB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  $<$<TARGET_EXISTS:reebtool>:REEBTOOL_PATH="$<TARGET_FILE:reebtool>">)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# reeb_add_test(<name> SOURCES <files>... LIBS <targets>...)
function(reeb_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES} $<TARGET_OBJECTS:reeb_catch_main>)
  target_link_libraries(test_${name} PRIVATE reeb_test_support ${ARG_LIBS})
  target_compile_options(test_${name} PRIVATE ${REEB_WARNINGS})
  if(TARGET reebtool)
    add_dependencies(test_${name} reebtool)
  endif()
  catch_discover_tests(test_${name} TEST_SPEC "${REEB_TEST_SPEC}" TEST_PREFIX "${name}: "
    PROPERTIES LABELS ${name})
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()

# An outside project links reeb::mesh through find_package(reeb) from an
# install prefix (examples/consumer).
if(NOT REEB_SANITIZE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 600)
endif()
