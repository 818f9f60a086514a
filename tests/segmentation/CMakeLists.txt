file(GLOB segmentation_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
reeb_add_test(segmentation SOURCES ${segmentation_tests} LIBS reeb::segmentation nlohmann_json::nlohmann_json)
