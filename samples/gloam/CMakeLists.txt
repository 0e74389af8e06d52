# Scene, camera and lighting options shared by the CLI and the viewer (samples/viewer).
add_library(gloam_sample_common STATIC common.cpp options.cpp)
target_include_directories(gloam_sample_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gloam_sample_common PUBLIC gloam CLI11::CLI11 PRIVATE gloam_warnings)

find_package(nlohmann_json 3 REQUIRED)
add_executable(gloam_cli main.cpp bench.cpp camera_path.cpp metrics.cpp sweep.cpp sweep_spec.cpp
                         graph_output.cpp temporal_bench.cpp refraction_report.cpp floor_report.cpp)
set_target_properties(gloam_cli PROPERTIES OUTPUT_NAME gloam)
target_include_directories(gloam_cli PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                           ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(gloam_cli PRIVATE gloam_sample_common gloam gloam_reference CLI11::CLI11
                      nlohmann_json::nlohmann_json gloam_warnings)
install(TARGETS gloam_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
