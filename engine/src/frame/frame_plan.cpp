#include "gloam/frame_plan.hpp"

#include <algorithm>
#include <string>

#include "gloam/error.hpp"

namespace gloam {

std::string_view toString(PassId p) {
  switch (p) {
    case PassId::GBuffer: return "gbuffer";
    case PassId::PreviewShade: return "preview_shade";
  }
  return "?";
}

std::string_view toString(ImageId i) {
  switch (i) {
    case ImageId::Depth: return "depth";
    case ImageId::GBuffer0: return "gbuffer0";
    case ImageId::GBuffer1: return "gbuffer1";
    case ImageId::GBuffer2: return "gbuffer2";
    case ImageId::Hdr: return "hdr";
    case ImageId::Count: break;
  }
  return "?";
}

bool FramePlan::has(PassId p) const {
  return std::find(passes.begin(), passes.end(), p) != passes.end();
}

const ImagePlan* FramePlan::image(ImageId id) const {
  for (const ImagePlan& i : images)
    if (i.id == id) return &i;
  return nullptr;
}

uint64_t FramePlan::imageBytes() const {
  uint64_t b = 0;
  for (const ImagePlan& i : images) b += i.bytes();
  return b;
}

namespace {
// Which pass produces each AOV in this build; empty: none yet (and why).
std::string_view missingProducer(Aov a) {
  switch (a) {
    case Aov::Ao:
    case Aov::AoRaw: return "SsaoPass is not implemented yet";
    case Aov::Reflection: return "ReflectionPass is not implemented yet";
    case Aov::Lights: return "LightCullingPass is not implemented yet";
    default: return {};
  }
}
}  // namespace

FramePlan planFrame(const SceneFeatures& f, const Settings& s) {
  validate(s);
  FramePlan plan;
  const uint32_t w = s.width, h = s.height;

  // G-buffer: always, it is the frame's foundation (an empty scene still clears it).
  plan.passes.push_back(PassId::GBuffer);
  plan.images.push_back({ImageId::Depth, VK_FORMAT_D32_SFLOAT, w, h, 4});
  plan.images.push_back({ImageId::GBuffer0, VK_FORMAT_R8G8B8A8_SRGB, w, h, 4});
  plan.images.push_back({ImageId::GBuffer1, VK_FORMAT_R16G16_SNORM, w, h, 4});
  plan.images.push_back({ImageId::GBuffer2, VK_FORMAT_R8G8B8A8_UNORM, w, h, 4});
  const bool hdr32 = s.hdr32;
  plan.images.push_back({ImageId::Hdr,
                         hdr32 ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT,
                         w, h, hdr32 ? 16u : 8u});
  if (f.maskDraws == 0)
    plan.notes.push_back("no MASK materials: alpha-mask G-buffer variant not built");
  else
    plan.notes.push_back(std::to_string(f.maskDraws) + " MASK draws: alpha-mask variant built");

  // Beauty: a placeholder until ShadingPass exists (the Lighting issue).
  plan.passes.push_back(PassId::PreviewShade);
  plan.notes.push_back("beauty is preview_shade (albedo x one directional light + ambient), a "
                       "placeholder until ShadingPass lands; " +
                       std::to_string(f.lights) + " scene lights not evaluated");

  if (f.blendDraws > 0) {
    plan.skippedDraws = f.blendDraws;
    plan.notes.push_back(std::to_string(f.blendDraws) +
                         " BLEND draws not rendered: TranslucentPass is not implemented yet");
  }

  // AOVs: an explicit request for one no pass produces is an error, never a black layer.
  const bool allAvailable = (s.aovs.bits & AovSet::kAllAvailable) != 0;
  plan.aovs.add(Aov::Beauty);
  for (uint32_t i = 0; i < uint32_t(Aov::Count); ++i) {
    Aov a = Aov(i);
    if (!s.aovs.has(a) || a == Aov::Beauty) continue;
    std::string_view missing = missingProducer(a);
    if (missing.empty()) {
      plan.aovs.add(a);
    } else if (allAvailable) {
      plan.notes.push_back("AOV '" + std::string(toString(a)) + "' omitted: " +
                           std::string(missing));
    } else {
      throw Error("AOV '" + std::string(toString(a)) + "' cannot be produced: " +
                  std::string(missing));
    }
  }
  return plan;
}

}  // namespace gloam
