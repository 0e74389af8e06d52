#pragma once
#include <vulkan/vulkan.h>

#include <memory>

#include "context.hpp"
#include "frame.hpp"
#include "frame_plan.hpp"
#include "scene.hpp"
#include "settings.hpp"

namespace gloam {

// Renders scenes with one Context. Owns the frame's images (allocated for the current
// plan only) and the uploaded scene (cached by Scene::geometryId()).
class Renderer {
 public:
  Renderer(std::shared_ptr<Context> context, const Settings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Records, submits and waits for one frame, then reads back beauty, the requested AOVs
  // and the GPU timings. Throws gloam::Error on invalid input.
  Frame render(const Scene& scene, const Camera& camera);

  // Changes size, preset or AOVs; images are reallocated on the next frame if needed.
  void setSettings(const Settings& settings);
  const Settings& settings() const;
  const FramePlan& plan() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gloam
