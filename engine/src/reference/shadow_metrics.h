#pragma once
// Shadow visibility of a frame (the `shadow` AOV) against the ray-traced reference
// (ShadowTracer::image): bench --reference with --shadows, docs/shadows.md "Metrics".
#include <cstddef>

#include "gloam/frame.hpp"
#include "reference/shadow_reference.h"

namespace gloam::reference {

struct ShadowMetricParams {
  double wrong = 0.5;        // a pixel is wrong when |engine - reference| > this
  int edgePixels = 2;        // "near a reference edge": within this many pixels (Chebyshev)
  double contactPixels = 8;  // "near a contact": the blocker within this many pixel footprints
};

// Over the measured pixels (ShadowVisibility::measured: a shadowed light reaches them). The
// four shares add up to `wrong`; every wrong pixel is counted once, in this order:
//   peterPanning: engine lit where the reference is shadowed (engine > reference) and the
//                 reference's nearest blocker is within contactPixels pixel footprints;
//   edge:         within edgePixels of a reference visibility edge (a measured pixel with a
//                 measured 4-neighbour on the other side of 0.5);
//   acne:         engine shadowed where the reference is lit (engine < reference);
//   missed:       the rest (engine lit where the reference is shadowed, away from contacts
//                 and edges: a shadow the maps lost, e.g. a caster thinner than a texel).
struct ShadowError {
  double mae = 0.0;
  double wrong = 0.0, peterPanning = 0.0, edge = 0.0, acne = 0.0, missed = 0.0;
  size_t pixels = 0;  // measured
};

// `engine`: the shadow AOV (1 channel, the reference's size). Throws gloam::Error when the
// sizes or channel counts differ.
ShadowError shadowError(const ImageData& engine, const ShadowVisibility& reference,
                        const ShadowMetricParams& params = {});

}  // namespace gloam::reference
