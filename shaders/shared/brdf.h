// GLSL and C++ (float) entry point of the shared BRDF; see brdf_body.h.
#ifndef GLOAM_SHARED_BRDF_H
#define GLOAM_SHARED_BRDF_H
#include "compat.h"
#ifdef __cplusplus
namespace gloam::shared {
using namespace glm;
using real = float;
using real3 = glm::vec3;
#else
#define real float
#define real3 vec3
#endif
#include "brdf_body.h"
#ifdef __cplusplus
}  // namespace gloam::shared
#endif
#endif
