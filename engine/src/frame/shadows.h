#pragma once
// Which lights get shadow maps this frame, and each map's matrix (docs/shadows.md). Pure: the
// renderer calls it per frame with the packed lights, the camera and the drawn bounds; unit
// tests call it directly.
#include <array>
#include <string>
#include <vector>

#include "frame/lights.h"
#include "gloam/frame_plan.hpp"
#include "gloam/scene.hpp"
#include "gloam/settings.hpp"
#include "shared/gpu_types.h"

namespace gloam {

struct ShadowSetup {
  std::array<shared::GpuShadowMap, GLOAM_MAX_SHADOW_MAPS> maps{};
  uint32_t count = 0;              // maps in use (the plan's shadowMaps, or fewer)
  std::vector<float> splits;       // the cascades' far view distances
  std::vector<std::string> notes;  // which lights got maps, and why (Stats::notes)
  std::vector<uint32_t>
      sceneLights;  // scene indices of the lights with maps (Stats::shadowedLights)
  // Packed indices of the spot and point lights with maps (GpuCamera::shadowedLocal).
  std::vector<uint32_t> packedLocal;
};

// Fills the plan's maps: `plan.shadowCascades` cascades for the brightest directional light,
// then maps for the `plan.shadowLocalLights` spot or point lights that matter most to the
// view (peak intensity x distance falloff from the camera, zero when its cull sphere misses
// the view's shadowed range): one for a spot light, six (a cube) for a point light. Writes spot.z (first map) and spot.w (map count) of the chosen
// packed lights. `sceneLights` gives the lights' scene indices for the notes; `bounds` the
// drawn geometry (every caster inside), `aspect` the image's. With `receivers` (the drawn
// boxes) the cascades start at the nearest view distance any of them reaches inside the
// view frustum (nearestVisibleDistance, quantized down to 1/8 octave so small moves keep the
// splits) instead of the camera's near plane, so no cascade covers only empty space.
ShadowSetup planShadows(PackedLights& lights, const std::vector<Light>& sceneLights,
                        const Camera& camera, float aspect, const Bounds& bounds,
                        const ShadowSettings& s, const FramePlan& plan,
                        const std::vector<Bounds>* receivers = nullptr);

// The smallest view distance (along the camera's forward axis) of a point that is inside one
// of `boxes` and inside the view frustum from `zNear` to `zFar`, each box's faces clipped to
// the frustum's planes; `zFar` when no box reaches into the frustum.
float nearestVisibleDistance(const std::vector<Bounds>& boxes, const Camera& camera, float aspect,
                             float zNear, float zFar);

// The cascades' far view distances over [zNear, zFar]: the practical split scheme, a blend of
// logarithmic and uniform splits (Zhang et al. 2006, "Parallel-split shadow maps"), lambda 0.75.
std::vector<float> cascadeSplits(float zNear, float zFar, uint32_t cascades);

}  // namespace gloam
