add_library(gt_scene STATIC scene.cpp data_source.cpp scene_parser.cpp quake_source.cpp glyph_set.cpp filters.cpp)
target_include_directories(gt_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_scene PUBLIC gt_materials glm::glm PRIVATE tomlplusplus::tomlplusplus)
