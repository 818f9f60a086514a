file(GLOB reebgraph_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(reebgraph SOURCES ${reebgraph_tests} LIBS reeb::reebgraph reeb::morse reeb::shapes nlohmann_json::nlohmann_json)
