# libfdi: everything below the DDS layer (model, simulator, scenarios, geometric synthesis,
# residuals, decision). Never depends on DDS. Each area adds its sources from its own folder.
add_library(fdi STATIC)
add_library(fdi::fdi ALIAS fdi)
target_include_directories(fdi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE fdi_warnings yaml-cpp)

add_subdirectory(src/model)
add_subdirectory(src/sim)
add_subdirectory(src/scenario)
add_subdirectory(src/io)
add_subdirectory(src/pipeline)
add_subdirectory(src/residual)
add_subdirectory(src/decision)
add_subdirectory(src/geometric)

add_subdirectory(cli)
