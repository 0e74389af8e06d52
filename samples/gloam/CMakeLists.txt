find_package(nlohmann_json 3 REQUIRED)
add_executable(gloam_cli main.cpp common.cpp options.cpp bench.cpp metrics.cpp sweep.cpp
               sweep_spec.cpp)
set_target_properties(gloam_cli PROPERTIES OUTPUT_NAME gloam)
target_include_directories(gloam_cli PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                           ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(gloam_cli PRIVATE gloam gloam_reference CLI11::CLI11
                      nlohmann_json::nlohmann_json gloam_warnings)
install(TARGETS gloam_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
