file(GLOB shapes_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(shapes SOURCES ${shapes_tests} LIBS reeb::shapes)
