# The glTF loader under libFuzzer, built with clang (Debian clang-14 + libclang-rt-14-dev)
# as its own small project so the main build keeps g++. tests/fuzz/run_fuzz.cmake
# configures, builds and runs it for a fixed number of iterations from ctest.
cmake_minimum_required(VERSION 3.25)
project(GloamFuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
add_executable(gltf_fuzz gltf_fuzz.cpp
  ${ROOT}/engine/src/scene/gltf_loader.cpp
  ${ROOT}/engine/src/scene/gltf_geometry.cpp
  ${ROOT}/engine/src/scene/gltf_materials.cpp
  ${ROOT}/engine/src/scene/gltf_guard.cpp
  ${ROOT}/engine/src/scene/gltf_files.cpp
  ${ROOT}/engine/src/scene/scene.cpp
  ${ROOT}/engine/src/scene/animation.cpp
  ${ROOT}/engine/src/scene/mesh_builders.cpp
  ${ROOT}/engine/src/scene/demo_courtyard.cpp)
target_include_directories(gltf_fuzz PRIVATE ${ROOT}/engine/include ${ROOT}/engine/src
                           ${ROOT}/shaders)
target_compile_options(gltf_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined)
target_link_options(gltf_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
# The hostile corpus (seeds, and the fuzz folder's buffer): compiled once, uninstrumented.
add_library(hostile_corpus STATIC ${ROOT}/tests/corpus/hostile.cpp)
target_include_directories(hostile_corpus PUBLIC ${ROOT}/tests)
target_link_libraries(gltf_fuzz PRIVATE glm::glm TinyGLTF::TinyGLTF hostile_corpus)
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE TinyGLTF::TinyGLTF hostile_corpus)
