// gloam bench --sweep: the speed/accuracy atlas (docs/tradeoffs.md). Runs every group's
// knob product (plus its presets) on every scene, with references computed once per scene,
// and writes the bench JSON schema plus a flat CSV with the Pareto front marked.
#include "sweep.h"

#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "camera_path.h"
#include "frame/lights.h"
#include "json.h"
#include "metrics.h"
#include "options.h"
#include "pareto.h"
#include "progress.h"
#include "reference/ao_metrics.h"
#include "reference/ao_reference.h"
#include "reference/reflection_reference.h"
#include "sweep_spec.h"

namespace gloam::cli {

namespace {

using Json = nlohmann::ordered_json;

struct Run {
  size_t scene = 0, group = 0;
  RunConfig config;
  std::string preset;  // set for a group's preset runs
  std::vector<Knob> swept;
};

struct Result {
  Summary frame;
  std::vector<std::pair<std::string, Summary>> passes;  // in recording order
  std::map<std::string, double> counters;
  std::map<std::string, double> errors;
  double cost = 0, error = 0;
  double costMin = 0;  // the same passes' fastest repeat: least disturbed by other load
  bool pareto = false;
  double margin = 0;
};

// The passes whose GPU time is a group's cost, and the error it minimizes.
const char* errorMetric(Effect e) {
  switch (e) {
    case Effect::Ssao:
      return "ao_mae";
    case Effect::Ssr:
      return "ssr_error";
    case Effect::Translucent:
      return "translucent_rmse_vs_all_lights";
    default:
      return "rgb_rmse_vs_forward";
  }
}
// With temporal reuse of the effect on, its resolve and the history pass (the geometry the
// resolves test against) are part of what a frame of it costs.
std::vector<std::string> costPasses(Effect e, bool pyramidForSsao, const TemporalSettings& t) {
  switch (e) {
    case Effect::Ssao: {
      std::vector<std::string> p = {"ssao", "ssao_blur"};
      if (pyramidForSsao) p.push_back("depth_pyramid");
      if (t.ao) p.insert(p.end(), {"ao_temporal", "history"});
      return p;
    }
    case Effect::Ssr: {
      std::vector<std::string> p = {"reflections", "composite"};
      if (t.ssr) p.insert(p.end(), {"ssr_temporal", "history"});
      return p;
    }
    case Effect::Tiles:
      return {"depth_pyramid", "light_culling", "shading"};
    case Effect::Translucent:
      return {"translucent"};
    default:
      return {};  // the whole frame
  }
}

std::string runLabel(const Run& r) {
  if (!r.preset.empty()) return "preset " + r.preset;
  std::string s;
  for (const Knob& k : r.swept)
    s += (s.empty() ? "" : " ") + k.name + "=" +
         (k.value.is_string() ? k.value.get<std::string>() : k.value.dump());
  return s.empty() ? "base" : s;
}

// A run's identity for "already run": with temporal reuse off its history and clamp knobs
// change nothing, so they do not tell two runs apart.
std::string identity(const RunConfig& c) {
  std::string s;
  for (const auto& [k, v] : knobValues(c)) {
    if (!temporalRun(c) && (k == "temporal.history" || k == "temporal.clamp_ssr")) continue;
    s += k + "=" + v + ";";
  }
  return s;
}

std::string csvField(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Per scene: the loaded scene (per light count for the demo) and its references, computed
// once and shared by every run that needs them.
struct SceneState {
  SweepScene desc;
  std::map<uint32_t, Scene> byLights;
  Frame geometry;                          // deferred, no effects: depth, normal, roughness AOVs
  std::map<float, ImageData> aoReference;  // by radius
  std::map<uint32_t, reference::ReflectionReference> mirrors;  // by light count
  std::map<std::string, Frame> forward32;                      // by lights + K
  std::map<std::string, TranslucentReference> translucent;     // by run identity at K = all
};

}  // namespace

int runSweep(const SweepArgs& a) {
  const SweepSpec spec = parseSweep(a.file);
  struct {
    double cost = 0, error = 0;
  } check;
  if (!a.frontCheck.empty()) {
    char tail = 0;
    if (std::sscanf(a.frontCheck.c_str(), "%lf,%lf%c", &check.cost, &check.error, &tail) != 2 ||
        !(check.cost >= 0 && check.cost < 1) || !(check.error >= 0 && check.error < 1))
      throw Error("--front-check '" + a.frontCheck +
                  "': expected COST,ERROR as fractions in [0, 1), e.g. 0.1,0.02");
  }
  std::string csvPath = a.csv;
  if (csvPath.empty() && !a.json.empty())
    csvPath = std::filesystem::path(a.json).replace_extension(".csv").string();
  std::vector<std::pair<std::string, const char*>> outputs;
  if (!a.json.empty()) outputs.push_back({a.json, "--json"});
  if (!csvPath.empty()) outputs.push_back({csvPath, "--csv"});
  if (!a.images.empty()) {
    if (!std::filesystem::is_directory(a.images))
      throw Error("--images '" + a.images + "': not a directory");
    outputs.push_back({a.images + "/.gloam-write-check", "--images"});  // it must take files
  }
  checkOutputs(outputs);

  // Scenes first: which groups apply to a scene depends on what it contains.
  std::vector<SceneState> scenes(spec.scenes.size());
  for (size_t i = 0; i < spec.scenes.size(); ++i) {
    scenes[i].desc = spec.scenes[i];
    scenes[i].byLights.emplace(spec.scenes[i].args.lights, loadScene(spec.scenes[i].args));
  }

  // Every run, validated before anything renders.
  std::vector<Run> runs;
  std::map<std::pair<size_t, int>, std::set<std::string>> seenByEffect;
  std::vector<std::string> skipped;
  for (size_t si = 0; si < scenes.size(); ++si) {
    const SweepScene& sd = scenes[si].desc;
    const Scene& scene0 = scenes[si].byLights.begin()->second;
    const SceneFeatures features = scene0.features();
    const bool demo = sd.args.scene.empty();
    for (size_t gi = 0; gi < spec.groups.size(); ++gi) {
      const SweepGroup& g = spec.groups[gi];
      if (!g.scenes.empty() &&
          std::find(g.scenes.begin(), g.scenes.end(), sd.label) == g.scenes.end())
        continue;
      bool sweepsLights = g.effect == Effect::Lights;
      for (const auto& [name, values] : g.knobs) sweepsLights |= name == "lights";
      const char* why = nullptr;
      if (sweepsLights && !demo) why = "a glTF scene brings its own lights";
      if (g.effect == Effect::Translucent && features.blendDraws == 0) why = "no BLEND material";
      if (g.effect == Effect::Ssr && !(features.minRoughness < SsrSettings{}.roughnessCutoff))
        why = "no surface smooth enough to reflect";
      if (why) {
        skipped.push_back("group '" + g.name + "' skips scene '" + sd.label + "': " + why);
        continue;
      }
      auto make = [&](Preset p, const std::vector<Knob>& swept) {
        Run r;
        r.scene = si;
        r.group = gi;
        r.config.settings.width = spec.width;
        r.config.settings.height = spec.height;
        r.config.lights = demo ? sd.args.lights : uint32_t(scene0.lights.size());
        applyPreset(r.config.settings, p);
        // The world-unit knobs follow the scene's size, as `gloam render` and `bench` set them
        // (scaleToScene); an explicit ao_radius, and a swept knob, are kept as given.
        gloam::scaleToScene(r.config.settings, features.size);
        if (sd.aoRadius > 0)
          r.config.settings.ssao.radius = r.config.settings.ssao.range = sd.aoRadius;
        for (const Knob& k : g.fixed) applyKnob(r.config, k.name, k.value);
        for (const Knob& k : swept) applyKnob(r.config, k.name, k.value);
        r.swept = swept;
        try {
          planFrame(features, r.config.settings, anyDeviceLimits());
        } catch (const Error& e) {
          throw Error("sweep '" + a.file + "': group '" + g.name + "', " + runLabel(r) + ": " +
                      e.what());
        }
        return r;
      };
      // A setting already run for this scene and effect (by another group) is not repeated.
      std::set<std::string>& seen = seenByEffect[{si, int(g.effect)}];
      for (Preset p : g.presets) {
        Run r = make(p, {});
        r.preset = std::string(toString(p));
        if (seen.insert(identity(r.config)).second) runs.push_back(r);
      }
      // The cartesian product of this group's knobs, on top of its base preset.
      std::vector<size_t> idx(g.knobs.size(), 0);
      while (!g.knobs.empty()) {
        std::vector<Knob> swept;
        for (size_t k = 0; k < g.knobs.size(); ++k)
          swept.push_back({g.knobs[k].first, g.knobs[k].second[idx[k]]});
        Run r = make(g.base, swept);
        if (seen.insert(identity(r.config)).second) runs.push_back(r);
        size_t k = 0;
        while (k < idx.size() && ++idx[k] == g.knobs[k].second.size()) idx[k++] = 0;
        if (k == idx.size()) break;
      }
    }
  }
  for (const std::string& s : skipped) std::fprintf(stderr, "gloam: note: %s\n", s.c_str());
  if (runs.empty()) throw Error("sweep '" + a.file + "': no run applies to any scene");

  auto ctx = makeContext();
  std::vector<Result> results(runs.size());
  Progress progress(runs.size());
  std::set<std::string> imagesWritten;

  // References for run `ri`, computed once per scene, radius and light count; and the
  // run's settings completed with what its errors need read back.
  std::vector<Settings> runSettings(runs.size());
  std::vector<std::string> fwdKeys(runs.size());
  std::vector<const TranslucentReference*> trefs(runs.size(), nullptr);
  auto prepareReferencesImpl = [&](size_t ri, const Scene& scene, const Camera& camera) {
    const Run& run = runs[ri];
    const SweepGroup& g = spec.groups[run.group];
    SceneState& st = scenes[run.scene];
    const bool demo = st.desc.args.scene.empty();
    const uint32_t lightKey = demo ? run.config.lights : st.desc.args.lights;
    Settings s = run.config.settings;

    // References (once per scene, radius, light count).
    if (st.geometry.beauty.pixels.empty()) {
      Settings ds = s;
      ds.mode = LightingMode::Deferred;
      ds.ssao.enabled = ds.ssr.enabled = false;
      ds.aovs = AovSet::of({Aov::Depth, Aov::Normal, Aov::Roughness});
      Scene unlit = scene;  // depth and normals do not depend on the lights
      unlit.lights.clear();
      st.geometry = Renderer(ctx, ds).render(unlit, camera);
    }
    const ImageData& depth = *st.geometry.find(Aov::Depth);
    const bool gbufferRun = s.mode != LightingMode::Forward;
    const float radius = s.ssao.radius;
    if (gbufferRun && !st.aoReference.count(radius)) {
      st.aoReference[radius] = reference::AoReference(scene).aoImage(
          camera, depth, *st.geometry.find(Aov::Normal), radius, spec.referenceRays);
      if (!a.images.empty() && st.aoReference.size() == 1) {
        ImageData ao = st.aoReference[radius];
        ao.layer = "ao";
        writeExr(a.images + "/" + st.desc.label + "_ao_reference.exr", {&ao});
      }
    }
    const std::string fwdKey = std::to_string(lightKey) + "/" + std::to_string(s.translucentLights);
    if (!st.forward32.count(fwdKey)) {
      Settings fs = s;
      fs.mode = LightingMode::Forward;
      fs.hdr32 = true;
      fs.gbuffer = GBufferPrecision::High;  // forward shades unquantized material inputs
      fs.aovs = AovSet::of({});
      st.forward32[fwdKey] = Renderer(ctx, fs).render(scene, camera);
    }
    const bool ssrRun = g.effect == Effect::Ssr && gbufferRun;
    if (ssrRun && !st.mirrors.count(lightKey)) {
      st.mirrors[lightKey] = reference::ReflectionTracer(scene).trace(
          camera, depth, *st.geometry.find(Aov::Normal), *st.geometry.find(Aov::Roughness),
          s.ssr.roughnessCutoff, packLights(scene.lights, s.lightCutoff), referenceAmbient(s));
      if (!a.images.empty()) {
        ImageData c = st.mirrors[lightKey].color;
        c.layer = "reflection";
        writeExr(a.images + "/" + st.desc.label + "_ssr_reference.exr", {&c});
      }
    }
    const TranslucentReference*& tref = trefs[ri];
    if (g.effect == Effect::Translucent) {
      RunConfig all = run.config;
      all.settings.translucentLights = 1024;
      const std::string key = identity(all);
      if (!st.translucent.count(key))
        st.translucent[key] = translucentReference(ctx, scene, camera, s);
      tref = &st.translucent[key];
    }

    // The run: one warm-up frame, then `repeats` timed frames (GPU timestamps).
    s.ssr.readHits = ssrRun && s.ssr.enabled;
    if (gbufferRun && s.ssao.enabled) s.aovs.add(Aov::Ao);
    if (s.ssr.readHits) s.aovs.add(Aov::Reflection);
    s.aovs.bits |= AovSet::kAllAvailable;
    runSettings[ri] = s;
    fwdKeys[ri] = fwdKey;
  };
  auto finishRun = [&](size_t ri, const Frame& last, const std::vector<double>& frameMs,
                       std::map<std::string, std::vector<double>>& passMs) {
    const Run& run = runs[ri];
    const SweepGroup& g = spec.groups[run.group];
    SceneState& st = scenes[run.scene];
    const bool demo = st.desc.args.scene.empty();
    const uint32_t lightKey = demo ? run.config.lights : st.desc.args.lights;
    const Scene& scene = st.byLights.at(lightKey);
    const Settings& s = runSettings[ri];
    const std::string& fwdKey = fwdKeys[ri];
    const TranslucentReference* tref = trefs[ri];
    const ImageData& depth = *st.geometry.find(Aov::Depth);
    const bool gbufferRun = s.mode != LightingMode::Forward;
    const bool ssrRun = g.effect == Effect::Ssr && gbufferRun;
    const float radius = s.ssao.radius;
    reportOverflow(last);
    Result& res = results[ri];
    res.frame = summarize(frameMs);
    for (const PassTiming& t : last.stats.passes)
      res.passes.push_back({t.name, summarize(passMs[t.name])});
    res.counters["bytes_allocated"] = double(last.stats.bytesAllocated);
    for (const char* key : {"lights_per_tile_mean", "lights_per_tile_max", "tile_overflows"}) {
      auto it = last.stats.counters.find(key);
      res.counters[key] = it != last.stats.counters.end() ? it->second : 0.0;
    }
    res.errors["rgb_rmse_vs_forward"] =
        relativeRmse(last.beauty, st.forward32[fwdKey].beauty, depth);
    if (gbufferRun) {
      // SSAO off is a point too: AO = 1 everywhere, against the same reference.
      ImageData ones = st.aoReference[radius];
      std::fill(ones.pixels.begin(), ones.pixels.end(), 1.0f);
      const ImageData& ao = s.ssao.enabled && last.find(Aov::Ao) ? *last.find(Aov::Ao) : ones;
      const reference::AoError e = reference::aoError(ao, st.aoReference[radius], depth);
      res.errors["ao_mae"] = e.mae;
      res.errors["ao_rmse"] = e.rmse;
      res.errors["ao_mae_halo"] = e.haloMae;
      res.errors["ao_mae_border"] = e.borderMae;
    }
    if (ssrRun) {
      SsrError e;  // SSR off: nothing found
      if (s.ssr.enabled && !last.reflectionHits.pixels.empty())
        e = ssrError(last, st.mirrors[lightKey], *st.geometry.find(Aov::Roughness));
      else
        e.precision = 1.0;
      res.errors["ssr_recall"] = e.recall;
      res.errors["ssr_precision"] = e.precision;
      res.errors["ssr_color_rmse"] = e.colorRmse;
      res.errors["ssr_mean_iterations"] = e.meanIterations;
      const double f1 =
          e.recall + e.precision > 0 ? 2 * e.recall * e.precision / (e.recall + e.precision) : 0.0;
      res.errors["ssr_error"] = 1.0 - f1;
    }
    if (tref) res.errors["translucent_rmse_vs_all_lights"] = translucentRmse(*tref, last);

    // Cost: the group's passes (the pyramid counts for SSAO only where SSAO alone needs it).
    Settings full = s;
    full.ssao.resolution = SsaoResolution::Full;
    const bool pyramidForSsao =
        s.ssao.resolution == SsaoResolution::Half &&
        !planFrame(scene.features(), full, anyDeviceLimits()).has(PassId::DepthPyramid);
    std::vector<std::string> cost = costPasses(g.effect, pyramidForSsao, s.temporal);
    // The second depth layer is what SSAO and SSR pay for reading it (knob depth_layers).
    if (s.depthLayers == 2 && (g.effect == Effect::Ssao || g.effect == Effect::Ssr))
      cost.push_back("depth_back");
    if (cost.empty()) res.cost = res.frame.median, res.costMin = res.frame.min;
    for (const auto& [name, sum] : res.passes)
      if (std::find(cost.begin(), cost.end(), name) != cost.end())
        res.cost += sum.median, res.costMin += sum.min;
    auto it = res.errors.find(errorMetric(g.effect));
    res.error = it != res.errors.end() ? it->second : std::nan("");

    if (!a.images.empty() && !run.preset.empty()) {
      const std::string path =
          a.images + "/" + st.desc.label + "_" + g.name + "_" + run.preset + ".exr";
      if (imagesWritten.insert(path).second) {
        std::vector<const ImageData*> layers{&last.beauty};
        for (Aov aov : {Aov::Ao, Aov::Reflection})
          if (last.find(aov)) layers.push_back(last.find(aov));
        writeExr(path, layers);
      }
    }
  };

  // The camera of frame i along the sweep's path from the scene's camera `start`; every run is
  // scored at the last frame's (on the static path: `start` itself, untouched).
  auto pathCameras = [&](const Scene& scene, const Camera& start) {
    std::vector<Camera> cams(spec.frames, start);
    if (spec.path == "static") return cams;
    const Bounds b = scene.bounds();
    const float focus =
        b.empty() ? 1.0f : std::max(glm::length(0.5f * (b.min + b.max) - start.position()), 1e-3f);
    const CameraPath path = makePath(spec.path, start, focus, double(spec.frames - 1) / spec.fps);
    for (uint32_t i = 0; i < spec.frames; ++i) cams[i] = path.at(double(i) / spec.fps, start);
    return cams;
  };

  // A run alive while its cell (scene x group) is timed.
  struct Live {
    std::unique_ptr<Renderer> renderer;
    const Scene* scene = nullptr;
    std::vector<Camera> path;  // frame i's camera (path[0]: the scene's camera)
    Camera camera;             // the scored camera: the path's last frame
    Settings settings;
    std::vector<double> frameMs;
    std::map<std::string, std::vector<double>> passMs;
    Frame last;
  };
  // Cell by cell: every run of a cell gets its own renderer and warm-up frame, then the cell's
  // runs take turns, one timed frame each per round. A burst of load on this shared machine
  // then spreads over all of a cell's runs instead of inflating one run's median.
  for (size_t cellBegin = 0; cellBegin < runs.size();) {
    size_t cellEnd = cellBegin;
    while (cellEnd < runs.size() && runs[cellEnd].scene == runs[cellBegin].scene &&
           runs[cellEnd].group == runs[cellBegin].group)
      ++cellEnd;
    std::vector<Live> live(cellEnd - cellBegin);
    // Timed frames per run: `repeats` of the same frame, or with temporal reuse on, the
    // `frames` of one accumulation from an empty history (the last one is scored).
    auto timedFrames = [&](size_t ri) {
      return temporalRun(runs[ri].config) ? spec.frames : spec.repeats;
    };
    uint32_t rounds = 0;
    for (size_t ri = cellBegin; ri < cellEnd; ++ri) rounds = std::max(rounds, timedFrames(ri));
    auto perRun = [&](size_t ri) { return 1.0 / double(timedFrames(ri) + 2); };
    double done = double(cellBegin);
    for (size_t ri = cellBegin; ri < cellEnd; ++ri) {
      const Run& run = runs[ri];
      SceneState& st = scenes[run.scene];
      const bool demo = st.desc.args.scene.empty();
      const uint32_t lightKey = demo ? run.config.lights : st.desc.args.lights;
      if (!st.byLights.count(lightKey)) {
        SceneArgs sa = st.desc.args;
        sa.lights = lightKey;
        st.byLights.emplace(lightKey, loadScene(sa));
      }
      Live& l = live[ri - cellBegin];
      l.scene = &st.byLights.at(lightKey);
      l.path = pathCameras(*l.scene, pickCamera(*l.scene, st.desc.args.camera));
      l.camera = l.path.back();
      l.settings = run.config.settings;
      prepareReferencesImpl(ri, *l.scene, l.camera);
      l.settings = runSettings[ri];
      // One warm-up frame: upload, pipeline creation, first touch.
      l.renderer = std::make_unique<Renderer>(ctx, l.settings);
      l.renderer->render(*l.scene, temporalRun(run.config) ? l.path.front() : l.camera);
      // The warm-up frame wrote history; the measured accumulation starts without it, at
      // frame 0 of the sampling sequence, as a fresh renderer's first frame would.
      if (temporalRun(run.config)) l.renderer->resetHistory();
      done += perRun(ri);
      progress.update(done, scenes[run.scene].desc.label + " " + spec.groups[run.group].name +
                                ": warm-up " + runLabel(run));
    }
    for (uint32_t r = 0; r < rounds; ++r)
      for (size_t ri = cellBegin; ri < cellEnd; ++ri) {
        if (r >= timedFrames(ri)) continue;
        Live& l = live[ri - cellBegin];
        const bool temporal = temporalRun(runs[ri].config);
        l.last = l.renderer->render(*l.scene, temporal ? l.path[r] : l.camera);
        l.frameMs.push_back(l.last.stats.frameMs);
        for (const PassTiming& t : l.last.stats.passes) l.passMs[t.name].push_back(t.ms);
        done += perRun(ri);
        progress.update(done, scenes[runs[ri].scene].desc.label + " " +
                                  spec.groups[runs[ri].group].name + ": round " +
                                  std::to_string(r + 1) + "/" + std::to_string(rounds));
      }
    for (size_t ri = cellBegin; ri < cellEnd; ++ri) {
      Live& l = live[ri - cellBegin];
      finishRun(ri, l.last, l.frameMs, l.passMs);
      l = Live{};
      done += perRun(ri);
      progress.update(done, scenes[runs[ri].scene].desc.label + " " +
                                spec.groups[runs[ri].group].name + ": " + runLabel(runs[ri]));
    }
    cellBegin = cellEnd;
  }
  progress.finish();
  const double seconds = progress.seconds();

  // The Pareto front per scene and effect (an effect's groups are one front).
  std::map<std::pair<size_t, int>, std::vector<size_t>> cells;
  for (size_t i = 0; i < runs.size(); ++i)
    cells[{runs[i].scene, int(spec.groups[runs[i].group].effect)}].push_back(i);
  for (const auto& [cell, members] : cells) {
    std::vector<ParetoPoint> pts;
    for (size_t i : members) pts.push_back({results[i].cost, results[i].error});
    const std::vector<bool> front = paretoFront(pts);
    const std::vector<double> margin = frontMargins(pts);
    for (size_t k = 0; k < members.size(); ++k) {
      results[members[k]].pareto = front[k];
      results[members[k]].margin = margin[k];
    }
  }

  // The temporal axis of the preset check: for each preset measured one frame at a time, the
  // most accurate run with temporal reuse on that has lower error at no more cost (median
  // per-frame ms) in the same scene and effect. Reported, never a failure: the presets stay
  // single-frame settings (docs/tradeoffs.md).
  std::vector<int> temporalWinner(runs.size(), -1);
  std::vector<bool> temporalCell(runs.size(), false);
  for (const auto& [cell, members] : cells) {
    bool any = false;
    for (size_t k : members) any |= temporalRun(runs[k].config);
    for (size_t i : members) {
      if (runs[i].preset.empty() || temporalRun(runs[i].config) || !any) continue;
      temporalCell[i] = true;
      const Result& p = results[i];
      for (size_t k : members) {
        const Result& q = results[k];
        if (!temporalRun(runs[k].config) || !(q.cost <= p.cost) || !(q.error < p.error)) continue;
        if (temporalWinner[i] < 0 || q.error < results[size_t(temporalWinner[i])].error)
          temporalWinner[i] = int(k);
      }
    }
  }

  // JSON (the bench schema, plus group, knobs, cost and front) and the flat CSV.
  JsonWriter j;
  j.beginObject();
  j.value("device", ctx->deviceName()).value("driver", ctx->driverInfo());
  j.value("sweep", spec.name).value("seconds", seconds);
  j.beginArray("runs");
  std::vector<std::string> passKeys = {
      "gbuffer", "depth_pyramid", "light_culling", "ssao",        "ssao_blur",
      "shading", "reflections",   "composite",     "translucent", "tonemap",
      "forward", "ao_temporal",   "ssr_temporal",  "history",     "depth_back"};
  std::vector<std::string> errorKeys = {"ao_mae",
                                        "ao_rmse",
                                        "ao_mae_halo",
                                        "ao_mae_border",
                                        "ssr_recall",
                                        "ssr_precision",
                                        "ssr_color_rmse",
                                        "ssr_mean_iterations",
                                        "ssr_error",
                                        "rgb_rmse_vs_forward",
                                        "translucent_rmse_vs_all_lights"};
  std::string csv = "scene,group,effect,preset,width,height,repeats,frames";
  for (const std::string& k : knobNames()) csv += "," + k;
  csv += ",frame_ms";
  for (const std::string& p : passKeys) csv += "," + p + "_ms";
  csv += ",cost_ms,cost_min_ms,error_metric,error";
  for (const std::string& e : errorKeys) csv += "," + e;
  csv += ",bytes_allocated,pareto,front_margin\n";
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& run = runs[i];
    const Result& res = results[i];
    const SweepGroup& g = spec.groups[run.group];
    const Settings& s = run.config.settings;
    const std::string label = scenes[run.scene].desc.label;
    j.beginObject();
    j.value("scene", label).value("width", spec.width).value("height", spec.height);
    j.value("mode", toString(s.mode)).value("preset", run.preset.empty() ? "" : run.preset);
    j.value("group", g.name).value("effect", toString(g.effect));
    j.value("ssr_mode", s.ssr.hiz ? "hiz" : "linear");
    j.value("ssao", s.ssao.enabled
                        ? std::to_string(s.ssao.rays) + "x" + std::to_string(s.ssao.steps)
                        : std::string("off"));
    j.value("lights", run.config.lights).value("repeats", spec.repeats);
    // Frames the scored image accumulates (it is the last of them): 1 without temporal reuse.
    j.value("frames", temporalRun(run.config) ? spec.frames : 1u);
    j.beginObject("knobs");
    for (const auto& [k, v] : knobValues(run.config)) j.value(k, v);
    j.endObject();
    j.beginObject("frame_ms").value("median", res.frame.median).value("min", res.frame.min);
    j.value("max", res.frame.max).endObject();
    j.beginObject("passes");
    for (const auto& [name, sum] : res.passes) {
      j.beginObject(name).value("median_ms", sum.median).value("min_ms", sum.min);
      j.value("max_ms", sum.max).endObject();
    }
    j.endObject();
    j.beginObject("counters");
    for (const auto& [k, v] : res.counters) j.value(k, v);
    j.endObject();
    j.beginObject("error");
    for (const auto& [k, v] : res.errors) j.value(k, v);
    j.endObject();
    j.value("cost_ms", res.cost).value("cost_min_ms", res.costMin);
    j.value("error_metric", errorMetric(g.effect));
    j.value("error_value", res.error).value("pareto", res.pareto);
    j.value("front_margin", res.margin);
    if (temporalCell[i])
      j.value("dominated_by_temporal",
              temporalWinner[i] < 0 ? std::string() : runLabel(runs[size_t(temporalWinner[i])]));
    j.endObject();

    csv += csvField(label) + "," + csvField(g.name) + "," + std::string(toString(g.effect)) + "," +
           run.preset + "," + std::to_string(spec.width) + "," + std::to_string(spec.height) + "," +
           std::to_string(spec.repeats) + "," +
           std::to_string(temporalRun(run.config) ? spec.frames : 1u);
    for (const auto& [k, v] : knobValues(run.config)) csv += "," + v;
    csv += "," + num(res.frame.median);
    for (const std::string& p : passKeys) {
      std::string v;
      for (const auto& [name, sum] : res.passes)
        if (name == p) v = num(sum.median);
      csv += "," + v;
    }
    csv += "," + num(res.cost) + "," + num(res.costMin) + "," + errorMetric(g.effect) + "," +
           num(res.error);
    for (const std::string& e : errorKeys) {
      auto it = res.errors.find(e);
      csv += "," + (it != res.errors.end() ? num(it->second) : std::string());
    }
    csv += "," + num(res.counters.at("bytes_allocated")) + "," + (res.pareto ? "1" : "0") + "," +
           num(res.margin) + "\n";
  }
  j.endArray();
  j.endObject();
  if (!a.json.empty()) writeText(a.json, j.str());
  if (!csvPath.empty()) writeFileAtomically(csvPath, csv, "CSV");

  // The summary: per scene and group, the presets and the front.
  std::printf("%-28s %-12s %-44s %10s %12s %6s %7s\n", "scene", "group", "run", "cost_ms", "error",
              "front", "margin");
  for (const auto& [cell, members] : cells)
    for (size_t i : members)
      if (results[i].pareto || !runs[i].preset.empty())
        std::printf("%-28s %-12s %-44.44s %10.2f %12.4g %6s %7.3f\n",
                    scenes[cell.first].desc.label.c_str(), spec.groups[runs[i].group].name.c_str(),
                    runLabel(runs[i]).c_str(), results[i].cost, results[i].error,
                    results[i].pareto ? "yes" : "", results[i].margin);
  std::printf("(%zu runs in %.0f s, %ux%u, GPU ms from timestamps, medians of %u repeats; %s)\n",
              runs.size(), seconds, spec.width, spec.height, spec.repeats,
              ctx->deviceName().c_str());
  bool anyTemporal = false;
  for (const Run& r : runs) anyTemporal |= temporalRun(r.config);
  if (anyTemporal)
    std::printf(
        "(temporal runs: error of frame %u of an accumulation along path '%s', cost "
        "the median of its %u frames)\n",
        spec.frames, spec.path.c_str(), spec.frames);
  for (size_t i = 0; i < runs.size(); ++i) {
    if (!temporalCell[i]) continue;
    const Result& p = results[i];
    std::string verdict = "no temporal setting has lower error at no more cost";
    if (temporalWinner[i] >= 0) {
      const Result& q = results[size_t(temporalWinner[i])];
      char buf[128];
      std::snprintf(buf, sizeof buf, " (%.2f ms, %.4g: %.1f %% cheaper, %.1f %% more accurate)",
                    q.cost, q.error, p.cost > 0 ? 100 * (p.cost - q.cost) / p.cost : 0.0,
                    100 * (p.error - q.error) / p.error);
      verdict = "DOMINATED by " + runLabel(runs[size_t(temporalWinner[i])]) + buf;
    }
    std::printf("temporal check: %s %s preset %s (%.2f ms, %.4g): %s\n",
                scenes[runs[i].scene].desc.label.c_str(),
                std::string(toString(spec.groups[runs[i].group].effect)).c_str(),
                runs[i].preset.c_str(), p.cost, p.error, verdict.c_str());
  }
  const int validation = validationExitCode(*ctx);
  if (validation != 0 || a.frontCheck.empty()) return validation;
  // The presets against the front: a preset fails when another setting of the same scene and
  // effect is both cheaper and more accurate by more than the stated fractions. Cost here is
  // the fastest repeat (other load on a shared machine only ever adds time), not the median.
  int behind = 0;
  for (const auto& [cell, members] : cells)
    for (size_t i : members) {
      if (runs[i].preset.empty()) continue;
      const Result& p = results[i];
      std::string by;
      double cheaper = 0, better = 0;
      for (size_t k : members) {
        const Result& q = results[k];
        // Like against like: a single-frame preset against single-frame settings (the
        // temporal axis is the report above), a temporal one against temporal ones.
        if (k == i || !(p.costMin > 0) || !(p.error > 0) ||
            temporalRun(runs[k].config) != temporalRun(runs[i].config))
          continue;
        const double dc = (p.costMin - q.costMin) / p.costMin, de = (p.error - q.error) / p.error;
        if (dc > check.cost && de > check.error && (by.empty() || de > better)) {
          by = runLabel(runs[k]);
          cheaper = dc;
          better = de;
        }
      }
      char verdict[256];
      if (by.empty())
        std::snprintf(verdict, sizeof verdict, "on or near the front");
      else
        std::snprintf(verdict, sizeof verdict,
                      "BEHIND: %s is %.1f %% cheaper and %.1f %% more accurate", by.c_str(),
                      100 * cheaper, 100 * better);
      std::printf(
          "front check (%.0f %% cost, %.0f %% error): %s %s preset %s (%.2f ms, %.4g): %s\n",
          100 * check.cost, 100 * check.error, scenes[cell.first].desc.label.c_str(),
          std::string(toString(Effect(cell.second))).c_str(), runs[i].preset.c_str(), p.costMin,
          p.error, verdict);
      behind += !by.empty();
    }
  if (behind > 0) {
    std::fprintf(stderr, "gloam: error: %d preset(s) behind the Pareto front (--front-check %s)\n",
                 behind, a.frontCheck.c_str());
    return 4;
  }
  return 0;
}

}  // namespace gloam::cli
