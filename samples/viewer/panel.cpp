#include "panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace viewer {

namespace {

template <typename E>
bool combo(const char* label, E& value, uint32_t count) {
  bool changed = false;
  if (ImGui::BeginCombo(label, std::string(gloam::toString(value)).c_str())) {
    for (uint32_t i = 0; i < count; ++i) {
      const bool selected = uint32_t(value) == i;
      if (ImGui::Selectable(std::string(gloam::toString(E(i))).c_str(), selected)) {
        changed = !selected;
        value = E(i);
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

bool sliderU(const char* label, uint32_t& v, uint32_t lo, uint32_t hi, bool log = false) {
  int i = int(v);
  const bool changed = ImGui::SliderInt(label, &i, int(lo), int(hi), "%d",
                                        log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
  if (changed) v = uint32_t(i);
  return changed;
}

void settingsSection(PanelState& st, const PanelInfo& info) {
  gloam::Settings& s = st.settings;
  bool c = false;
  c |= combo("view", s.view, uint32_t(gloam::View::Count));
  if (combo("preset", st.preset, 4)) {
    gloam::applyPreset(s, st.preset);
    c = true;
  }
  c |= combo("mode", s.mode, 4);
  int tile = s.tileSize == 8 ? 0 : s.tileSize == 16 ? 1 : 2;
  if (ImGui::Combo("tile size", &tile,
                   "8\0"
                   "16\0"
                   "32\0")) {
    s.tileSize = 8u << tile;
    c = true;
  }
  c |= sliderU("tile capacity", s.tileCapacity, 1, 1024, true);
  c |= ImGui::SliderFloat("exposure", &s.exposure, 0.05f, 16.0f, "%.2f",
                          ImGuiSliderFlags_Logarithmic);
  if (info.demo) {
    sliderU("lights", st.lights, 0, 4096, true);
    st.lightsChanged |= ImGui::IsItemDeactivatedAfterEdit();
  } else {
    ImGui::Text("lights: %zu (from the file)", info.scene.lights.size());
  }
  if (ImGui::CollapsingHeader("SSAO", ImGuiTreeNodeFlags_DefaultOpen)) {
    c |= ImGui::Checkbox("ssao on", &s.ssao.enabled);
    c |= ImGui::SliderFloat("radius", &s.ssao.radius, 0.01f, 10.0f, "%.3f",
                            ImGuiSliderFlags_Logarithmic);
    c |= sliderU("rays", s.ssao.rays, 1, 64);
    c |= sliderU("steps##ssao", s.ssao.steps, 1, 32);
    c |= ImGui::Checkbox("blur", &s.ssao.blur);
    ImGui::SameLine();
    c |= ImGui::Checkbox("noise", &s.ssao.noise);
    bool half = s.ssao.resolution == gloam::SsaoResolution::Half;
    if (ImGui::Checkbox("half resolution", &half)) {
      s.ssao.resolution = half ? gloam::SsaoResolution::Half : gloam::SsaoResolution::Full;
      c = true;
    }
    if (half) s.ssao.blur = true;  // the blur upsamples half-resolution AO
  }
  bool high = s.gbuffer == gloam::GBufferPrecision::High;
  if (ImGui::Checkbox("high-precision G-buffer", &high)) {
    s.gbuffer = high ? gloam::GBufferPrecision::High : gloam::GBufferPrecision::Compact;
    c = true;
  }
  ImGui::SameLine();
  c |= ImGui::Checkbox("RGBA32F HDR", &s.hdr32);
  if (ImGui::CollapsingHeader("SSR", ImGuiTreeNodeFlags_DefaultOpen)) {
    c |= ImGui::Checkbox("ssr on", &s.ssr.enabled);
    int mode = s.ssr.hiz ? 0 : 1;
    if (ImGui::Combo("march", &mode,
                     "hi-z\0"
                     "linear\0")) {
      s.ssr.hiz = mode == 0;
      c = true;
    }
    c |= sliderU("iterations", s.ssr.maxIterations, 1, 512, true);
    c |= sliderU("steps##ssr", s.ssr.steps, 1, 512, true);
    c |= ImGui::SliderFloat("roughness cutoff", &s.ssr.roughnessCutoff, 0.0f, 1.0f);
    c |= sliderU("recover", s.ssr.recover, 0, 8);
    c |= ImGui::SliderFloat("thickness", &s.ssr.thickness, 0.01f, 1.0f);
    c |= ImGui::Checkbox("diffuse only", &s.ssr.diffuseOnly);
    ImGui::SameLine();
    int fallback = int(s.ssr.fallback);
    if (ImGui::Combo("fallback", &fallback, "none\0sky\0probe\0")) {
      s.ssr.fallback = gloam::SsrFallback(fallback);
      c = true;
    }
    // The second depth layer (docs/ssr.md, docs/ssao.md): SSAO and SSR read each surface's
    // thickness; the "depth_back" view shows the layer.
    bool twoLayers = s.depthLayers == 2;
    if (ImGui::Checkbox("2 depth layers", &twoLayers)) {
      s.depthLayers = twoLayers ? 2 : 1;
      c = true;
    }
  }
  // Temporal reuse (docs/temporal.md); the "history" view shows each pixel's age: dark blue
  // where history was just rejected (fly fast past a column to see disocclusion and ghosts).
  if (ImGui::CollapsingHeader("Temporal", ImGuiTreeNodeFlags_DefaultOpen)) {
    c |= ImGui::Checkbox("AO##temporal", &s.temporal.ao);
    ImGui::SameLine();
    c |= ImGui::Checkbox("SSR##temporal", &s.temporal.ssr);
    ImGui::SameLine();
    c |= ImGui::Checkbox("clamp SSR", &s.temporal.clampSsr);
    c |= sliderU("max history", s.temporal.maxHistory, 1, 256, true);
    c |= sliderU("blur shrink age", s.temporal.shrinkAge, 0, 64);
    c |= combo("motion", s.temporal.velocity, 3);
    if (ImGui::Button("reset history")) st.resetHistory = true;
    ImGui::SameLine();
    if (ImGui::Button("show history age")) {
      s.view = s.view == gloam::View::History ? gloam::View::Beauty : gloam::View::History;
      c = true;
    }
  }
  // Shadow maps (docs/shadows.md); "show cascades" and "show shadow map" toggle their views.
  if (ImGui::CollapsingHeader("Shadows", ImGuiTreeNodeFlags_DefaultOpen)) {
    c |= ImGui::Checkbox("shadows on", &s.shadows.enabled);
    // A power of two, 64..4096 (the CLI's --shadow-size range), as its exponent.
    int sizeLog = 6;
    while (sizeLog < 12 && (1u << sizeLog) < s.shadows.mapSize) ++sizeLog;
    if (ImGui::SliderInt("map size", &sizeLog, 6, 12, std::to_string(1u << sizeLog).c_str())) {
      s.shadows.mapSize = 1u << sizeLog;
      c = true;
    }
    c |= sliderU("cascades", s.shadows.cascades, 1, 4);
    c |= sliderU("PCF texels", s.shadows.pcf, 1, 7);
    c |= sliderU("shadowed lights", s.shadows.localLights, 0, 4);  // spot/point
    c |= sliderU("contact steps", s.shadows.contactSteps, 0, 32);
    if (ImGui::Button("show cascades")) {
      s.view = s.view == gloam::View::Cascades ? gloam::View::Beauty : gloam::View::Cascades;
      c = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("show shadow map")) {
      s.view = s.view == gloam::View::ShadowMap ? gloam::View::Beauty : gloam::View::ShadowMap;
      c = true;
    }
  }
  if (ImGui::CollapsingHeader("Translucency")) {
    c |= sliderU("lights K", s.translucentLights, 0, 64);
    // Screen-space refraction of transmitting materials (docs/transmission.md); 0: opaque.
    c |= sliderU("refraction levels", s.refractionLevels, 0, 12);
  }
  st.changed |= c;
}

void camerasSection(PanelState& st, const PanelInfo& info) {
  ImGui::Text("fly: WASD, Q/E, Shift; drag to turn (%.2f units/s)", info.flySpeed);
  const size_t n = info.scene.cameras.size();
  if (n == 0 && ImGui::Button("default camera")) st.cameraRequest = 0;
  for (size_t i = 0; i < n; ++i) {
    const std::string label =
        std::to_string(i + 1) + ": " +
        (info.scene.cameras[i].name.empty() ? "camera" : info.scene.cameras[i].name);
    if (ImGui::Button(label.c_str())) st.cameraRequest = int(i);
    if (i + 1 < n && (i + 1) % 4 != 0) ImGui::SameLine();
  }
}

void statsSection(const PanelInfo& info) {
  const gloam::Stats& s = info.stats;
  ImGui::Text("GPU %.2f ms  frame %.1f ms  record %.2f ms", s.frameMs, info.cpuFrameMs,
              info.recordMs);
  ImGui::TextDisabled("2 frames in flight; uploaded %llu bytes",
                      static_cast<unsigned long long>(s.bytesUploaded));
  if (ImGui::BeginTable("passes", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    for (const gloam::PassTiming& t : s.passes) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(t.name.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%8.3f ms", t.ms);
    }
    ImGui::EndTable();
  }
  ImGui::Text("allocated: frame %.2f MiB, scene %.2f MiB", double(s.bytesAllocated) / 1048576.0,
              double(s.sceneBytes) / 1048576.0);
  ImGui::Text("triangles: %llu", static_cast<unsigned long long>(s.triangles));
  if (ImGui::TreeNode("plan notes")) {
    for (const std::string& n : s.notes) ImGui::BulletText("%s", n.c_str());
    ImGui::TreePop();
  }
}

}  // namespace

void drawPanel(PanelState& st, const PanelInfo& info) {
  // At most half the window wide and its height tall (it scrolls), so the scene stays visible.
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(
      ImVec2(std::min(340.0f, 0.5f * float(info.width)), std::max(60.0f, float(info.height) - 16)),
      ImGuiCond_FirstUseEver);
  ImGui::Begin("Gloam");
  ImGui::Text("%s  %ux%u", info.scene.name.c_str(), info.width, info.height);
  ImGui::TextDisabled("%s", info.device.c_str());
  if (ImGui::CollapsingHeader("GPU time per pass", ImGuiTreeNodeFlags_DefaultOpen))
    statsSection(info);
  settingsSection(st, info);
  if (!st.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", st.error.c_str());
  if (ImGui::CollapsingHeader("Cameras", ImGuiTreeNodeFlags_DefaultOpen)) camerasSection(st, info);
  if (ImGui::CollapsingHeader("Motion", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::Checkbox("orbit lights", &st.orbitLights);
    if (!info.scene.animations.empty()) {
      const gloam::Animation& a = info.scene.animations[0];
      ImGui::Checkbox("play", &st.playing);
      ImGui::SameLine();
      ImGui::TextUnformatted(a.name.c_str());
      ImGui::SliderFloat("time", &st.animationTime, 0.0f, std::max(a.duration(), 1e-3f), "%.2f s");
    } else {
      ImGui::TextDisabled("no glTF animation");
    }
  }
  if (ImGui::Button("save EXR + PNG (F12 / P)")) st.saveRequested = true;
  if (!st.lastSaved.empty()) ImGui::TextWrapped("saved %s", st.lastSaved.c_str());
  ImGui::End();
}

}  // namespace viewer
