#include "floor_report.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "bench/floor_bench.h"
#include "metrics.h"
#include "vk/device.h"

namespace gloam::cli {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

double floorBandwidth(Context& ctx) {
  vk::Device& d = ctx.device();
  if (d.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) return kNaN;
  // 256 MiB each way: far past any cache, a copy engine's or a shader's stream alike.
  const double gbps = floors::FloorBench::measureBandwidth(d, 256ull << 20);
  return gbps > 0.0 ? gbps : kNaN;
}

std::map<std::string, FloorRow> measureFloors(Context& ctx, const Renderer& renderer,
                                              const Settings& settings, const Frame& last,
                                              const Scene& scene, const Camera& camera,
                                              uint32_t repeats, double bandwidthGBps) {
  floors::FloorFrame f;
  f.settings = settings;
  f.plan = renderer.plan();
  f.scene = &scene;
  f.viewProj = camera.projection(float(settings.width) / float(settings.height)) * camera.view();
  auto it = last.stats.counters.find("lights_per_tile_mean");
  f.lightsPerTileMean = it != last.stats.counters.end() ? it->second : 0.0;
  f.lights = uint32_t(scene.lights.size());
  for (const Light& l : scene.lights) f.directionalLights += l.type == LightType::Directional;
  f.lightsPerPixel = floors::lightEvaluationsPerPixel(
      last, f.plan.tiledShading, f.lights - std::min(f.lights, f.directionalLights),
      f.directionalLights);
  floors::FloorBench bench(ctx.device(), f);
  const std::map<std::string, std::vector<double>> ms = bench.run(repeats);
  std::map<std::string, FloorRow> out;
  for (const PassTiming& t : last.stats.passes)
    out[t.name] = {kNaN, kNaN, floors::noFloorReason(t.name)};
  for (const floors::Floor& fl : bench.floors()) {
    FloorRow& r = out[fl.pass];
    auto m = ms.find(fl.pass);
    r.floorMs = m != ms.end() ? summarize(m->second).median : kNaN;
    r.definition = fl.definition;
    r.bytes = fl.bytes;
    r.operations = fl.operations;
    // W x H x bytes per pixel / bandwidth: bytes / (GB/s) = ns; / 1e6 = ms.
    r.bandwidthMs = std::isfinite(bandwidthGBps) ? double(fl.bytes) / bandwidthGBps / 1e6 : kNaN;
  }
  return out;
}

void printFloors(const std::vector<PassTiming>& passes, const std::map<std::string, double>& ms,
                 const std::map<std::string, FloorRow>& floors, double frameMs) {
  std::printf("  %-14s %9s %9s %7s %9s  %s\n", "pass", "ms", "floor ms", "ratio", "bw ms", "floor");
  double passSum = 0.0, floorSum = 0.0;
  for (const PassTiming& t : passes) {
    const double m = ms.at(t.name);
    const FloorRow& f = floors.at(t.name);
    char bw[32] = "-", fl[32] = "-", ratio[32] = "-";
    if (std::isfinite(f.floorMs)) {
      std::snprintf(fl, sizeof fl, "%.2f", f.floorMs);
      std::snprintf(ratio, sizeof ratio, "%.1fx", m / f.floorMs);
      passSum += m;
      floorSum += f.floorMs;
    }
    if (std::isfinite(f.bandwidthMs)) std::snprintf(bw, sizeof bw, "%.3f", f.bandwidthMs);
    std::printf("  %-14s %9.2f %9s %7s %9s  %s\n", t.name.c_str(), m, fl, ratio, bw,
                f.definition.c_str());
  }
  if (floorSum > 0.0)
    std::printf("  passes with a floor: %.2f ms, their floors %.2f ms (%.1fx); frame %.2f ms\n",
                passSum, floorSum, passSum / floorSum, frameMs);
}

}  // namespace gloam::cli
