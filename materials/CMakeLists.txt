add_library(gt_materials STATIC colormap.cpp colormap_tables.cpp textures.cpp)
target_include_directories(gt_materials PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_materials PUBLIC glm::glm)
