file(GLOB mesh_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(mesh SOURCES ${mesh_tests} LIBS reeb::mesh nlohmann_json::nlohmann_json)
