cmake_minimum_required(VERSION 3.25)
project(Gloam VERSION 0.1.0 LANGUAGES CXX)

# Gloam: a Vulkan deferred-shading module. See ../shared/DESIGN.md and docs/.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GLOAM_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(GLOAM_BUILD_TESTS "Build the test suite" ON)
option(GLOAM_BUILD_SAMPLES "Build the gloam CLI" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Every dependency is a Debian 12 package; third_party_notes/ says why each is here.
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(TinyGLTF REQUIRED)

add_library(gloam_warnings INTERFACE)
target_compile_options(gloam_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-missing-field-initializers $<$<BOOL:${GLOAM_WERROR}>:-Werror>)

include(GloamShaders)
add_subdirectory(engine)

if(GLOAM_BUILD_SAMPLES)
  find_package(CLI11 REQUIRED)
  add_subdirectory(samples/gloam)
  add_subdirectory(samples/embed)
  # The viewer is optional: built when GLFW and ImGui are installed (CI installs both).
  find_package(glfw3 3.3 QUIET)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
  endif()
  if(glfw3_FOUND AND IMGUI_FOUND)
    message(STATUS "gloam-viewer: building (GLFW ${glfw3_VERSION}, ImGui ${IMGUI_VERSION})")
    add_subdirectory(samples/viewer)
  else()
    message(STATUS "gloam-viewer: NOT built: needs GLFW 3.3 and ImGui "
                   "(Debian: apt-get install libglfw3-dev libimgui-dev)")
  endif()
endif()

if(GLOAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Install a CMake package so a host application can find_package(Gloam).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS gloam gloam_shaders EXPORT GloamTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY engine/include/gloam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT GloamTargets NAMESPACE Gloam:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gloam)
configure_package_config_file(cmake/GloamConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/GloamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gloam)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/GloamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/GloamConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/GloamConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Gloam)
