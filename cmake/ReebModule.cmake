# reeb_add_module(<name> [DEPENDS <module>...] [PUBLIC_LIBS <lib>...] [PRIVATE_LIBS <lib>...])
#
# Declares the static library reeb_<name> with alias reeb::<name> from
# modules/<name>/src/*.cpp, with public headers in modules/<name>/include
# (included as "reeb/<name>/<file>.h"). DEPENDS lists other reeb modules
# (without the namespace). The target is installed and exported as reeb::<name>.
function(reeb_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.h")
  set(target reeb_${name})
  add_library(${target} STATIC ${sources} ${headers})
  add_library(reeb::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE ${REEB_WARNINGS})
  foreach(dep IN LISTS ARG_DEPENDS)
    target_link_libraries(${target} PUBLIC reeb::${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC reeb::openmesh ${ARG_PUBLIC_LIBS})
  if(ARG_PRIVATE_LIBS)
    target_link_libraries(${target} PRIVATE ${ARG_PRIVATE_LIBS})
  endif()
  install(TARGETS ${target} EXPORT reebTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
