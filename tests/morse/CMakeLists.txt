file(GLOB morse_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(morse SOURCES ${morse_tests} LIBS reeb::morse nlohmann_json::nlohmann_json)
