// The shared BRDF (shaders/shared/brdf_body.h) in double precision, for the CPU reference
// renderer and for measuring how far the float version (shared/brdf.h, what the GPU runs)
// drifts from it. Literally the same source text, so the two cannot disagree on a formula.
#pragma once
#include <glm/glm.hpp>

#include "shared/compat.h"

namespace gloam::shared_d {
using namespace glm;
using real = double;
using real3 = glm::dvec3;
// brdf_body.h has no include guard on purpose (it is included once per precision); its
// GLOAM_PI / GLOAM_MIN_* macros expand to `real(...)`, so they resolve to double here, and
// redefining them with identical text when shared/brdf.h is also included is well-formed.
#include "shared/brdf_body.h"
}  // namespace gloam::shared_d
