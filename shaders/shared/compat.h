// Lets the headers in shaders/shared/ compile both as GLSL and as C++ (with GLM), so the
// GPU and the CPU references run literally the same formulas.
#ifndef GLOAM_SHARED_COMPAT_H
#define GLOAM_SHARED_COMPAT_H
#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#define GLOAM_NAMESPACE_BEGIN \
  namespace gloam::shared {   \
  using namespace glm;        \
  using uint = uint32_t;
#define GLOAM_NAMESPACE_END }
#define GLOAM_FN inline
// GPU-visible structs: std430/std140-compatible C++ mirrors, sizes static_asserted.
#define GLOAM_STRUCT(name) struct alignas(16) name
#define GLOAM_ASSERT_SIZE(name, bytes) static_assert(sizeof(name) == (bytes), #name " size");
#else
#define GLOAM_NAMESPACE_BEGIN
#define GLOAM_NAMESPACE_END
#define GLOAM_FN
#define GLOAM_STRUCT(name) struct name
#define GLOAM_ASSERT_SIZE(name, bytes)
#endif
#endif
