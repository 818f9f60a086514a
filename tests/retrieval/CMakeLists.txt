file(GLOB retrieval_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(retrieval SOURCES ${retrieval_tests} LIBS reeb::retrieval nlohmann_json::nlohmann_json)
