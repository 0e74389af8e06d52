#pragma once
// `gloam bench --reference` on a scene with transmitting surfaces (docs/transmission.md): the
// engine's slab model of screen-space refraction against rays traced through the real glass.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "gloam/gloam.hpp"
#include "json.h"

namespace gloam::cli {

struct RefractionReport {
  std::string material;  // the whole scene's figures when empty; else one material's
  bool measured = false;
  uint32_t pixels = 0;  // transmitting pixels
  // Shares of those by reference::RefractionClass (Visible .. Internal): what screen space can
  // and cannot see.
  double visible = 0, hidden = 0, offScreen = 0, miss = 0, internal = 0;
  // Over Visible pixels: how far (pixels) the model reads from where the traced ray lands, and
  // the relative RMSE of the lit opaque image at the two points (what the pane shows, before
  // its tint); the same for the sphere-chord alternative.
  double meanShiftPx = 0, p95ShiftPx = 0, colorRmse = 0;
  double chordMeanShiftPx = 0, chordColorRmse = 0;
  std::vector<RefractionReport> perMaterial;  // the same figures, one per glass material
};

// `depth`: the frame's depth AOV (linear view depth; transmitting surfaces write none).
RefractionReport refractionReport(const std::shared_ptr<Context>& ctx, const Scene& scene,
                                  const Camera& camera, const Settings& settings,
                                  const ImageData& depth);
void writeRefraction(JsonWriter& j, const RefractionReport& r);

}  // namespace gloam::cli
