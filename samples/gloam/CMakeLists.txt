add_executable(gloam_cli main.cpp common.cpp)
set_target_properties(gloam_cli PROPERTIES OUTPUT_NAME gloam)
target_link_libraries(gloam_cli PRIVATE gloam CLI11::CLI11 gloam_warnings)
install(TARGETS gloam_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
