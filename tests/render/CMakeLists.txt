file(GLOB render_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(render SOURCES ${render_tests} LIBS reeb::render)
