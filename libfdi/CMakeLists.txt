# libfdi: everything below the DDS layer (model, simulator, scenarios, geometric synthesis,
# residuals, decision). Never depends on DDS. Each area adds its sources from its own folder.
add_library(fdi STATIC)
add_library(fdi::fdi ALIAS fdi)
target_include_directories(fdi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(fdi PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE fdi_warnings yaml-cpp)
# cereal (Debian libcereal-dev, header-only, deploy/setup.sh): the portable binary archives of
# src/pipeline/pipeline_state.cpp, the one file that includes it; no public header does.
find_path(FDI_CEREAL_INCLUDE_DIR cereal/archives/portable_binary.hpp)
if(NOT FDI_CEREAL_INCLUDE_DIR)
  message(FATAL_ERROR "cereal not found (cereal/archives/portable_binary.hpp): "
                      "apt-get install libcereal-dev (deploy/setup.sh installs it)")
endif()
target_include_directories(fdi SYSTEM PRIVATE ${FDI_CEREAL_INCLUDE_DIR})

add_subdirectory(src/model)
add_subdirectory(src/sim)
add_subdirectory(src/scenario)
add_subdirectory(src/io)
add_subdirectory(src/pipeline)
add_subdirectory(src/residual)
add_subdirectory(src/decision)
add_subdirectory(src/geometric)

add_subdirectory(cli)
