file(GLOB geodesics_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(geodesics SOURCES ${geodesics_tests} LIBS reeb::geodesics)
