# gloam-viewer: GLFW window + ImGui panel, a host application of the library (docs/viewer.md).
# ImGui 1.86 from Debian (libimgui-dev) ships its GLFW and Vulkan backends inside libimgui.a.
add_executable(gloam_viewer main.cpp viewer_app.cpp vulkan_host.cpp fly_camera.cpp panel.cpp)
set_target_properties(gloam_viewer PROPERTIES OUTPUT_NAME gloam-viewer)
target_include_directories(gloam_viewer SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS}
                           ${IMGUI_INCLUDEDIR}/backends)
target_link_libraries(gloam_viewer PRIVATE gloam_sample_common gloam PkgConfig::IMGUI glfw
                      Vulkan::Vulkan gloam_warnings)
install(TARGETS gloam_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
