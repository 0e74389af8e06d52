#include "sweep_spec.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "camera_path.h"
#include "options.h"

namespace gloam::cli {

using Json = nlohmann::ordered_json;

namespace {

constexpr std::array<std::string_view, 6> kEffects = {"ssao",      "ssr",         "tiles",
                                                      "precision", "translucent", "lights"};

std::string str(const Json& v) {
  return v.dump();
}

bool asBool(const std::string& knob, const Json& v) {
  if (!v.is_boolean()) throw Error("knob '" + knob + "' wants true or false, got " + str(v));
  return v.get<bool>();
}
uint32_t asUint(const std::string& knob, const Json& v) {
  if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 1000000)
    throw Error("knob '" + knob + "' wants a non-negative integer, got " + str(v));
  return uint32_t(v.get<int64_t>());
}
float asFloat(const std::string& knob, const Json& v) {
  if (!v.is_number()) throw Error("knob '" + knob + "' wants a number, got " + str(v));
  return v.get<float>();
}
std::string asString(const std::string& knob, const Json& v, std::string_view choices) {
  if (!v.is_string())
    throw Error("knob '" + knob + "' wants one of " + std::string(choices) + ", got " + str(v));
  return v.get<std::string>();
}
[[noreturn]] void badChoice(const std::string& knob, const Json& v, std::string_view choices) {
  throw Error("knob '" + knob + "': unknown value " + str(v) + " (known: " + std::string(choices) +
              ")");
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

void checkKeys(const Json& obj, const std::set<std::string>& allowed, const std::string& where) {
  for (auto it = obj.begin(); it != obj.end(); ++it)
    if (!allowed.count(it.key())) {
      std::string known;
      for (const std::string& k : allowed) known += (known.empty() ? "" : ", ") + k;
      throw Error(where + ": unknown key '" + it.key() + "' (known: " + known + ")");
    }
}

uint32_t uintField(const Json& obj, const char* key, uint32_t fallback, uint32_t lo, uint32_t hi,
                   const std::string& where) {
  if (!obj.contains(key)) return fallback;
  const Json& v = obj[key];
  if (!v.is_number_integer() || v.get<int64_t>() < lo || v.get<int64_t>() > hi)
    throw Error(where + ": '" + key + "' must be an integer in " + std::to_string(lo) + ".." +
                std::to_string(hi) + ", got " + str(v));
  return uint32_t(v.get<int64_t>());
}

std::string stringField(const Json& obj, const char* key, const std::string& where) {
  if (!obj[key].is_string()) throw Error(where + ": '" + key + "' must be a string");
  return obj[key].get<std::string>();
}

Preset presetOf(const Json& v, const std::string& where) {
  auto p = v.is_string() ? parsePreset(v.get<std::string>()) : std::nullopt;
  if (!p)
    throw Error(where + ": unknown preset " + str(v) +
                " (known: fast, balanced, quality, reference)");
  return *p;
}

}  // namespace

std::string_view toString(Effect e) {
  return kEffects.at(size_t(e));
}

const std::vector<std::string>& knobNames() {
  static const std::vector<std::string> names = {"ssao.enabled",
                                                 "ssao.rays",
                                                 "ssao.steps",
                                                 "ssao.noise",
                                                 "ssao.blur",
                                                 "ssao.blur_normals",
                                                 "ssao.radius",
                                                 "ssao.resolution",
                                                 "guard_band",
                                                 "ssr.enabled",
                                                 "ssr.mode",
                                                 "ssr.iterations",
                                                 "ssr.steps",
                                                 "ssr.recover",
                                                 "ssr.thickness",
                                                 "ssr.fallback",
                                                 "depth_layers",
                                                 "tile_size",
                                                 "tile_capacity",
                                                 "culling",
                                                 "gbuffer",
                                                 "specular_aa",
                                                 "coverage_mips",
                                                 "hdr32",
                                                 "translucent_lights",
                                                 "mode",
                                                 "lights",
                                                 "temporal.ao",
                                                 "temporal.ssr",
                                                 "temporal.history",
                                                 "temporal.clamp_ssr"};
  return names;
}

void applyKnob(RunConfig& run, const std::string& k, const Json& v) {
  Settings& s = run.settings;
  if (k == "ssao.enabled")
    s.ssao.enabled = asBool(k, v);
  else if (k == "ssao.rays")
    s.ssao.rays = asUint(k, v);
  else if (k == "ssao.steps")
    s.ssao.steps = asUint(k, v);
  else if (k == "ssao.noise")
    s.ssao.noise = asBool(k, v);
  else if (k == "ssao.blur")
    s.ssao.blur = asBool(k, v);
  else if (k == "ssao.blur_normals")
    s.ssao.blurNormals = asBool(k, v);
  else if (k == "ssao.radius")
    s.ssao.radius = s.ssao.range = asFloat(k, v);
  else if (k == "ssao.resolution") {
    auto r = parseSsaoResolution(asString(k, v, "full, half"));
    if (!r) badChoice(k, v, "full, half");
    s.ssao.resolution = *r;
  } else if (k == "guard_band") {
    s.guardBand = asUint(k, v);
    if (s.guardBand > 16384) throw Error("knob 'guard_band' must be 0..16384 px, got " + str(v));
  } else if (k == "ssr.enabled")
    s.ssr.enabled = asBool(k, v);
  else if (k == "ssr.mode") {
    const std::string m = asString(k, v, "hiz, linear");
    if (m != "hiz" && m != "linear") badChoice(k, v, "hiz, linear");
    s.ssr.hiz = m == "hiz";
  } else if (k == "ssr.iterations")
    s.ssr.maxIterations = asUint(k, v);
  else if (k == "ssr.steps")
    s.ssr.steps = asUint(k, v);
  else if (k == "ssr.recover")
    s.ssr.recover = asUint(k, v);
  else if (k == "ssr.fallback") {
    auto f = parseSsrFallback(asString(k, v, "none, sky, probe"));
    if (!f) badChoice(k, v, "none, sky, probe");
    s.ssr.fallback = *f;
  }
  else if (k == "depth_layers")
    s.depthLayers = asUint(k, v);
  else if (k == "ssr.thickness")
    s.ssr.thickness = asFloat(k, v);
  else if (k == "tile_size")
    s.tileSize = asUint(k, v);
  else if (k == "tile_capacity")
    s.tileCapacity = asUint(k, v);
  else if (k == "culling") {
    auto m = parseCullingMode(asString(k, v, "bounds, mask, boxes"));
    if (!m) badChoice(k, v, "bounds, mask, boxes");
    s.culling = *m;
  } else if (k == "gbuffer") {
    auto p = parseGBufferPrecision(asString(k, v, "compact, high"));
    if (!p) badChoice(k, v, "compact, high");
    s.gbuffer = *p;
  } else if (k == "specular_aa") {
    auto p = parseSpecularAa(asString(k, v, "off, toksvig, geometric, toksvig+geometric"));
    if (!p) badChoice(k, v, "off, toksvig, geometric, toksvig+geometric");
    s.textures.specularAa = *p;
  } else if (k == "coverage_mips")
    s.textures.coverageMips = asBool(k, v);
  else if (k == "hdr32")
    s.hdr32 = asBool(k, v);
  else if (k == "translucent_lights")
    s.translucentLights = asUint(k, v);
  else if (k == "mode")
    s.mode = parseMode(asString(k, v, "forward, deferred, tiled, volumes"));
  else if (k == "lights") {
    run.lights = asUint(k, v);
    if (run.lights > 65536) throw Error("knob 'lights' must be 0..65536, got " + str(v));
  } else if (k == "temporal.ao")
    s.temporal.ao = asBool(k, v);
  else if (k == "temporal.ssr")
    s.temporal.ssr = asBool(k, v);
  else if (k == "temporal.history") {
    s.temporal.maxHistory = asUint(k, v);
    if (s.temporal.maxHistory < 1 || s.temporal.maxHistory > 256)
      throw Error("knob 'temporal.history' must be 1..256 frames, got " + str(v));
  } else if (k == "temporal.clamp_ssr")
    s.temporal.clampSsr = asBool(k, v);
  else {
    std::string known;
    for (const std::string& n : knobNames()) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown knob '" + k + "' (known: " + known + ")");
  }
}

std::vector<std::pair<std::string, std::string>> knobValues(const RunConfig& run) {
  const Settings& s = run.settings;
  auto b = [](bool v) { return std::string(v ? "true" : "false"); };
  return {{"ssao.enabled", b(s.ssao.enabled)},
          {"ssao.rays", std::to_string(s.ssao.rays)},
          {"ssao.steps", std::to_string(s.ssao.steps)},
          {"ssao.noise", b(s.ssao.noise)},
          {"ssao.blur", b(s.ssao.blur)},
          {"ssao.blur_normals", b(s.ssao.blurNormals)},
          {"ssao.radius", fmt(s.ssao.radius)},
          {"ssao.resolution", std::string(toString(s.ssao.resolution))},
          {"guard_band", std::to_string(s.guardBand)},
          {"ssr.enabled", b(s.ssr.enabled)},
          {"ssr.mode", s.ssr.hiz ? "hiz" : "linear"},
          {"ssr.iterations", std::to_string(s.ssr.maxIterations)},
          {"ssr.steps", std::to_string(s.ssr.steps)},
          {"ssr.recover", std::to_string(s.ssr.recover)},
          {"ssr.thickness", fmt(s.ssr.thickness)},
          {"ssr.fallback", std::string(toString(s.ssr.fallback))},
          {"depth_layers", std::to_string(s.depthLayers)},
          {"tile_size", std::to_string(s.tileSize)},
          {"tile_capacity", std::to_string(s.tileCapacity)},
          {"culling", std::string(toString(s.culling))},
          {"gbuffer", std::string(toString(s.gbuffer))},
          {"specular_aa", std::string(toString(s.textures.specularAa))},
          {"coverage_mips", b(s.textures.coverageMips)},
          {"hdr32", b(s.hdr32)},
          {"translucent_lights", std::to_string(s.translucentLights)},
          {"mode", std::string(toString(s.mode))},
          {"lights", std::to_string(run.lights)},
          {"temporal.ao", b(s.temporal.ao)},
          {"temporal.ssr", b(s.temporal.ssr)},
          {"temporal.history", std::to_string(s.temporal.maxHistory)},
          {"temporal.clamp_ssr", b(s.temporal.clampSsr)}};
}

SweepSpec parseSweep(const std::string& path) {
  const std::string where = "sweep '" + path + "'";
  std::ifstream in(path);
  if (!in) throw Error(where + ": cannot open the file");
  Json doc;
  try {
    doc = Json::parse(in);
  } catch (const Json::parse_error& e) {
    throw Error(where + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw Error(where + ": the top level must be a JSON object");
  checkKeys(doc,
            {"name", "width", "height", "repeats", "reference_rays", "frames", "path", "fps",
             "scenes", "groups"},
            where);
  SweepSpec spec;
  if (doc.contains("name")) spec.name = stringField(doc, "name", where);
  spec.width = uintField(doc, "width", spec.width, 1, 16384, where);
  spec.height = uintField(doc, "height", spec.height, 1, 16384, where);
  spec.repeats = uintField(doc, "repeats", spec.repeats, 1, 1000, where);
  spec.referenceRays = uintField(doc, "reference_rays", spec.referenceRays, 1, 65536, where);
  // At least 2: one frame of temporal reuse has no history and measures nothing temporal.
  spec.frames = uintField(doc, "frames", spec.frames, 2, 1000, where);

  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (doc.contains("path")) {
    spec.path = stringField(doc, "path", where);
    bool builtin = false;
    for (const char* n : {"static", "orbit", "dolly", "strafe"}) builtin |= spec.path == n;
    if (!builtin) {
      std::filesystem::path p = spec.path;
      if (p.is_relative()) p = dir / p;
      spec.path = p.string();
      try {
        loadPath(spec.path);  // a bad file fails now, before anything renders
      } catch (const Error& e) {
        throw Error(where + ": 'path': " + e.what());
      }
    }
  }
  if (doc.contains("fps")) {
    const Json& v = doc["fps"];
    if (!v.is_number() || !(v.get<double>() > 0.0) || !(v.get<double>() <= 1000.0))
      throw Error(where + ": 'fps' must be a number in (0, 1000], got " + str(v));
    spec.fps = v.get<double>();
  }
  if (!doc.contains("scenes") || !doc["scenes"].is_array() || doc["scenes"].empty())
    throw Error(where + ": 'scenes' must be a non-empty array");
  std::set<std::string> labels;
  for (const Json& sc : doc["scenes"]) {
    const std::string sw = where + ": scene " + str(sc);
    if (!sc.is_object()) throw Error(sw + ": a scene must be an object");
    checkKeys(sc, {"demo", "gltf", "label", "lights", "camera", "ao_radius"}, sw);
    SweepScene s;
    if (sc.contains("demo") == sc.contains("gltf"))
      throw Error(sw + ": give exactly one of 'demo' and 'gltf'");
    if (sc.contains("demo")) {
      s.args.demo = stringField(sc, "demo", sw);
      s.label = s.args.demo;
    } else {
      std::filesystem::path p = stringField(sc, "gltf", sw);
      if (p.is_relative()) p = dir / p;
      if (!std::filesystem::exists(p))
        throw Error(sw + ": glTF file '" + p.string() + "' not found");
      s.args.scene = p.string();
      s.label = p.stem().string();
    }
    if (sc.contains("label")) s.label = stringField(sc, "label", sw);
    s.args.lights = uintField(sc, "lights", 64, 0, 65536, sw);
    s.args.camera = int(uintField(sc, "camera", 0, 0, 1000, sw));
    if (sc.contains("ao_radius")) {
      if (!sc["ao_radius"].is_number() || !(sc["ao_radius"].get<double>() > 0))
        throw Error(sw + ": 'ao_radius' must be a positive number");
      s.aoRadius = sc["ao_radius"].get<float>();
    }
    if (!labels.insert(s.label).second) throw Error(where + ": two scenes named '" + s.label + "'");
    spec.scenes.push_back(s);
  }

  if (!doc.contains("groups") || !doc["groups"].is_array() || doc["groups"].empty())
    throw Error(where + ": 'groups' must be a non-empty array");
  std::set<std::string> groupNames;
  for (const Json& g : doc["groups"]) {
    if (!g.is_object() || !g.contains("name") || !g["name"].is_string())
      throw Error(where + ": every group must be an object with a 'name'");
    SweepGroup group;
    group.name = g["name"].get<std::string>();
    const std::string gw = where + ": group '" + group.name + "'";
    if (!groupNames.insert(group.name).second) throw Error(gw + ": the name is used twice");
    checkKeys(g, {"name", "effect", "base", "presets", "fixed", "knobs", "scenes"}, gw);
    if (!g.contains("effect")) throw Error(gw + ": 'effect' is required");
    const std::string effect = stringField(g, "effect", gw);
    size_t e = 0;
    while (e < kEffects.size() && kEffects[e] != effect) ++e;
    if (e == kEffects.size())
      throw Error(gw + ": unknown effect '" + effect +
                  "' (known: ssao, ssr, tiles, precision, translucent, lights)");
    group.effect = Effect(e);
    if (g.contains("base")) group.base = presetOf(g["base"], gw);
    if (g.contains("presets")) {
      if (!g["presets"].is_array()) throw Error(gw + ": 'presets' must be an array");
      for (const Json& p : g["presets"]) group.presets.push_back(presetOf(p, gw));
    }
    RunConfig probe;  // type-checks every value now, before anything renders
    if (g.contains("fixed")) {
      if (!g["fixed"].is_object()) throw Error(gw + ": 'fixed' must be an object of knob: value");
      for (auto it = g["fixed"].begin(); it != g["fixed"].end(); ++it) {
        try {
          applyKnob(probe, it.key(), it.value());
        } catch (const Error& err) {
          throw Error(gw + ": fixed: " + err.what());
        }
        group.fixed.push_back({it.key(), it.value()});
      }
    }
    if (g.contains("knobs")) {
      if (!g["knobs"].is_object())
        throw Error(gw + ": 'knobs' must be an object of knob: [values]");
      for (auto it = g["knobs"].begin(); it != g["knobs"].end(); ++it) {
        if (!it.value().is_array() || it.value().empty())
          throw Error(gw + ": knob '" + it.key() + "' needs a non-empty array of values");
        std::vector<Json> values;
        for (const Json& v : it.value()) {
          try {
            applyKnob(probe, it.key(), v);
          } catch (const Error& err) {
            throw Error(gw + ": " + err.what());
          }
          values.push_back(v);
        }
        group.knobs.push_back({it.key(), values});
      }
    }
    if (group.knobs.empty() && group.presets.empty())
      throw Error(gw + ": nothing to run (no knobs and no presets)");
    if (g.contains("scenes")) {
      if (!g["scenes"].is_array()) throw Error(gw + ": 'scenes' must be an array of labels");
      for (const Json& s : g["scenes"]) {
        if (!s.is_string() || !labels.count(s.get<std::string>()))
          throw Error(gw + ": unknown scene " + str(s) + " (give a scene's label)");
        group.scenes.push_back(s.get<std::string>());
      }
    }
    spec.groups.push_back(group);
  }
  return spec;
}

}  // namespace gloam::cli
