# Every folder here is one module (reeb::<name>); each declares itself with
# reeb_add_module(). Links between modules resolve at generate time, so the
# order of the folders does not matter.
file(GLOB module_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS module_dirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
