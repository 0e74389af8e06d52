# Shaders: compiled at build time, embedded as SPIR-V words (cmake/GloamShaders.cmake).
gloam_add_shaders(TARGET gloam_shaders
  SOURCES
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.vert
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.frag
    ${PROJECT_SOURCE_DIR}/shaders/gbuffer.frag@VELOCITY
    ${PROJECT_SOURCE_DIR}/shaders/forward.frag
    ${PROJECT_SOURCE_DIR}/shaders/depth_pyramid.comp
    ${PROJECT_SOURCE_DIR}/shaders/depth_pyramid.comp@PYRAMID_FULL_RES
    ${PROJECT_SOURCE_DIR}/shaders/light_culling.comp
    ${PROJECT_SOURCE_DIR}/shaders/light_culling.comp@CULL_GROUPS
    ${PROJECT_SOURCE_DIR}/shaders/light_culling.comp@CULL_MASK
    ${PROJECT_SOURCE_DIR}/shaders/light_culling.comp@CULL_BOXES
    ${PROJECT_SOURCE_DIR}/shaders/shading.comp
    ${PROJECT_SOURCE_DIR}/shaders/shading.comp@HDR32
    ${PROJECT_SOURCE_DIR}/shaders/shading_classify.comp
    ${PROJECT_SOURCE_DIR}/shaders/tonemap.comp
    ${PROJECT_SOURCE_DIR}/shaders/present.vert
    ${PROJECT_SOURCE_DIR}/shaders/present.frag
    ${PROJECT_SOURCE_DIR}/shaders/debug_view.comp
    ${PROJECT_SOURCE_DIR}/shaders/ssao.comp
    ${PROJECT_SOURCE_DIR}/shaders/ssao_blur.comp
    ${PROJECT_SOURCE_DIR}/shaders/ssao.comp@SSAO_HALF
    ${PROJECT_SOURCE_DIR}/shaders/ssao.comp@DEPTH_BACK
    ${PROJECT_SOURCE_DIR}/shaders/ssao.comp@SSAO_TEMPORAL
    ${PROJECT_SOURCE_DIR}/shaders/ssao.comp@SSAO_TEMPORAL_RAW
    ${PROJECT_SOURCE_DIR}/shaders/ssao_blur.comp@SSAO_HALF
    ${PROJECT_SOURCE_DIR}/shaders/ssao_blur.comp@BLUR_TILES
    ${PROJECT_SOURCE_DIR}/shaders/translucent.frag
    ${PROJECT_SOURCE_DIR}/shaders/refraction_mips.comp
    ${PROJECT_SOURCE_DIR}/shaders/light_volume.vert
    ${PROJECT_SOURCE_DIR}/shaders/light_volume.frag
    ${PROJECT_SOURCE_DIR}/shaders/shadow.vert
    ${PROJECT_SOURCE_DIR}/shaders/shadow.frag
    ${PROJECT_SOURCE_DIR}/shaders/shadow.vert@ALPHA_MASK
    ${PROJECT_SOURCE_DIR}/shaders/shadow.frag@ALPHA_MASK
    ${PROJECT_SOURCE_DIR}/shaders/ssr.comp
    ${PROJECT_SOURCE_DIR}/shaders/ssr.comp@SSR_COMPACT
    ${PROJECT_SOURCE_DIR}/shaders/ssr_classify.comp
    ${PROJECT_SOURCE_DIR}/shaders/ssr.comp@DEPTH_BACK
    ${PROJECT_SOURCE_DIR}/shaders/depth_back.frag
    ${PROJECT_SOURCE_DIR}/shaders/ssr.comp@SSR_COMPACT_DEPTH_BACK
    ${PROJECT_SOURCE_DIR}/shaders/temporal.comp
    ${PROJECT_SOURCE_DIR}/shaders/temporal.comp@TEMPORAL_SSR
    ${PROJECT_SOURCE_DIR}/shaders/temporal.comp@TEMPORAL_SSR_COMPACT
    ${PROJECT_SOURCE_DIR}/shaders/temporal.comp@TEMPORAL_AO_TILES
    ${PROJECT_SOURCE_DIR}/shaders/ssr_composite.comp
    ${PROJECT_SOURCE_DIR}/shaders/ssr_composite.comp@HDR32
    ${PROJECT_SOURCE_DIR}/shaders/ssr_composite.comp@SSR_COMPACT
    ${PROJECT_SOURCE_DIR}/shaders/ssr_composite.comp@SSR_COMPACT_HDR32
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_taps.comp
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_taps.comp@FLOOR_R32F
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_taps.comp@FLOOR_RGBA16F
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_taps.comp@FLOOR_RGBA8
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_gbuffer.comp
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_raster.vert
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_raster.frag
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_gbuffer.comp@HDR32
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_shading.comp
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_blur.comp
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_shading.comp@HDR32
    ${PROJECT_SOURCE_DIR}/shaders/floor/floor_culling.comp
  INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/shaders)

add_library(gloam STATIC
  src/vk/check.cpp
  src/vk/context.cpp
  src/vk/device.cpp
  src/vk/memory.cpp
  src/vk/program.cpp
  src/vk/resources.cpp
  src/vk/sync.cpp
  src/vk/timestamps.cpp
  src/graph/frame_graph.cpp
  src/graph/executor.cpp
  src/graph/graph_dot.cpp
  src/passes/gbuffer_pass.cpp
  src/passes/depth_back_pass.cpp
  src/passes/scene_raster.cpp
  src/passes/shadow_pass.cpp
  src/passes/forward_pass.cpp
  src/passes/depth_pyramid_pass.cpp
  src/passes/light_culling_pass.cpp
  src/passes/shading_pass.cpp
  src/passes/tonemap_pass.cpp
  src/passes/present_pass.cpp
  src/passes/debug_view_pass.cpp
  src/passes/ssao_pass.cpp
  src/passes/translucent_pass.cpp
  src/passes/refraction_pass.cpp
  src/passes/light_volume_pass.cpp
  src/passes/ssr_pass.cpp
  src/passes/temporal_pass.cpp
  src/frame/frame_plan.cpp
  src/frame/frame_builder.cpp
  src/frame/frame_decode.cpp
  src/frame/host_target.cpp
  src/frame/lights.cpp
  src/frame/probe.cpp
  src/frame/shadows.cpp
  src/frame/readback.cpp
  src/frame/renderer.cpp
  src/frame/settings.cpp
  src/frame/minification.cpp
  src/scene/scene.cpp
  src/scene/mesh_builders.cpp
  src/scene/animation.cpp
  src/scene/demo_courtyard.cpp
  src/scene/gpu_scene.cpp
  src/scene/texture_mips.cpp
  src/scene/gltf_loader.cpp
  src/scene/gltf_geometry.cpp
  src/scene/gltf_materials.cpp
  src/scene/gltf_guard.cpp
  src/scene/gltf_files.cpp
  src/io/exr.cpp
  src/io/png.cpp
  src/io/output.cpp
  src/io/frame.cpp
  src/bench/floor_kernels.cpp
  src/bench/floor_bench.cpp)
add_library(Gloam::gloam ALIAS gloam)
target_include_directories(gloam
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(gloam
  PUBLIC Vulkan::Vulkan glm::glm
  PRIVATE gloam_shaders OpenEXR::OpenEXR PNG::PNG Threads::Threads TinyGLTF::TinyGLTF
          $<BUILD_INTERFACE:gloam_warnings>)

# CPU references (tests, bench, `gloam reference`): double-precision lighting and Embree
# ray-traced AO. Kept out of libgloam so a host application does not link Embree.
find_package(embree 3 REQUIRED)
add_library(gloam_reference STATIC
  src/reference/lighting_reference.cpp
  src/reference/embree_scene.cpp
  src/reference/ao_reference.cpp
  src/reference/reflection_reference.cpp
  src/reference/refraction_reference.cpp
  src/reference/ao_metrics.cpp
  src/reference/shadow_reference.cpp
  src/reference/shadow_metrics.cpp
  src/reference/culling_metrics.cpp)
target_include_directories(gloam_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
                           ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(gloam_reference PUBLIC gloam PRIVATE embree gloam_warnings)
