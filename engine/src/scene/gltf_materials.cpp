// glTF materials, textures and images: factors held to the ranges the spec gives them (so no
// AOV can hold Inf), textures made once per (image, colour space, sampler), and tinygltf's
// image callback, which reads each image's header before anything is decoded.
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gloam/error.hpp"
#include "scene/gltf_guard.h"
#include "scene/gltf_internal.h"
#include "shared/gpu_types.h"

namespace gloam::gltf {

using std::to_string;

bool supportedExtension(const std::string& extension) {
  for (const char* e : {"KHR_lights_punctual", "KHR_materials_emissive_strength",
                        "KHR_texture_transform", "KHR_mesh_quantization",
                        "KHR_materials_transmission", "KHR_materials_volume"})
    if (extension == e) return true;
  return false;
}

std::string ignoredExtensionNote(const std::string& e) {
  // What an ignored extension costs the picture, for the ones the Khronos sample assets use
  // (docs/gltf.md has the whole table).
  static const std::map<std::string, std::string> why{
      // The ior bends refracted light (docs/transmission.md); reflection keeps F0 = 0.04.
      {"KHR_materials_ior",
       "the ior bends refracted light, but the dielectric specular stays F0 = 0.04 (ior 1.5)"},
      {"KHR_materials_clearcoat", "the clear coat layer is not drawn (the base layer is)"},
      {"KHR_materials_sheen", "no sheen lobe (the base layer is drawn)"},
      {"KHR_materials_specular", "the dielectric specular stays F0 = 0.04, white"},
      {"KHR_materials_iridescence", "no thin-film colour shift"},
      {"KHR_materials_anisotropy", "highlights are isotropic"},
      {"KHR_materials_dispersion", "all wavelengths refract alike"},
      {"KHR_materials_diffuse_transmission", "no light passes through diffusely"},
      {"KHR_materials_unlit", "unlit materials are lit like the core material"},
      {"KHR_materials_variants", "only the default material of each primitive is used"},
      {"KHR_materials_pbrSpecularGlossiness",
       "the metallic-roughness fallback of the material is used"},
      {"KHR_draco_mesh_compression", "only an uncompressed fallback can be drawn"},
      {"EXT_meshopt_compression", "only an uncompressed fallback can be drawn"},
      {"KHR_texture_basisu", "KTX2 textures have no PNG/JPEG fallback here: untextured"},
      {"EXT_texture_webp", "WebP textures are not decoded: the PNG/JPEG fallback or none"},
      {"EXT_mesh_gpu_instancing", "instanced nodes are drawn once, at the node"},
      {"KHR_xmp_json_ld", "metadata only"},
      {"KHR_animation_pointer", "animations are ignored"},
  };
  const auto it = why.find(e);
  return "extension '" + e + "' is not supported; ignored" +
         (it == why.end() ? std::string() : " (" + it->second + ")");
}

void noteExtension(Context& ctx, const std::string& e) {
  if (!supportedExtension(e)) ctx.warnOnce("extension " + e, ignoredExtensionNote(e));
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

bool toRgba8(const std::vector<unsigned char>& pixels, int width, int height, int channels,
             int bits, std::vector<uint8_t>& rgba, std::string& why) {
  if (width < 1 || height < 1 || channels < 1 || channels > 4 || (bits != 8 && bits != 16)) {
    why = std::to_string(width) + "x" + std::to_string(height) + ", " + std::to_string(channels) +
          " channels of " + std::to_string(bits) + " bits is not a supported layout";
    return false;
  }
  const size_t texels = size_t(width) * size_t(height);
  const size_t bytes = bits / 8;
  if (pixels.size() != texels * size_t(channels) * bytes) {
    why = std::to_string(pixels.size()) + " bytes of pixels, expected " + std::to_string(width) +
          "x" + std::to_string(height) + "x" + std::to_string(channels) + "x" +
          std::to_string(bytes);
    return false;
  }
  // 16-bit samples are native-endian uint16 (stb_image); their high byte is the 8-bit value
  // rounded down, which is what an 8-bit upload can hold.
  const auto sample = [&](size_t texel, int c) -> uint8_t {
    const size_t at = (texel * size_t(channels) + size_t(c)) * bytes;
    if (bytes == 1) return pixels[at];
    uint16_t v;
    std::memcpy(&v, &pixels[at], 2);
    return static_cast<uint8_t>(v >> 8);
  };
  rgba.resize(texels * 4);
  for (size_t t = 0; t < texels; ++t) {
    uint8_t* o = &rgba[t * 4];
    if (channels <= 2) {  // grey, or grey + alpha
      o[0] = o[1] = o[2] = sample(t, 0);
      o[3] = channels == 2 ? sample(t, 1) : 255;
    } else {
      for (int c = 0; c < 3; ++c) o[c] = sample(t, c);
      o[3] = channels == 4 ? sample(t, 3) : 255;
    }
  }
  return true;
}

// tinygltf 2.7.0 passes an image's bytes as &buffer.data[view.byteOffset] with the view's
// byteLength without checking that the view lies inside its buffer, and hands any bytes to
// stb_image, which decodes whatever size a header declares (a 516 KB PNG declaring
// 23000x23000 took 4 GB). So: the view is checked, then the header is read, its size held to
// the budget, and only then is the image decoded (by tinygltf's stb_image, always to RGBA).
bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
               int width, int height, const unsigned char* bytes, int size, void* user) {
  auto& guard = *static_cast<ImageGuard*>(user);
  const Context& ctx = *guard.ctx;
  const std::string who = label("image", size_t(index), image->name);
  const auto refuse = [&](const std::string& why) {
    if (guard.error.empty()) guard.error = why;
    if (err) *err += why + "\n";
    return false;
  };
  if (image->bufferView >= 0) {
    const tinygltf::Model& model = *guard.model;
    const size_t v = static_cast<size_t>(image->bufferView);
    const tinygltf::BufferView* view =
        v < model.bufferViews.size() ? &model.bufferViews[v] : nullptr;
    const bool inside =
        view && view->buffer >= 0 && static_cast<size_t>(view->buffer) < model.buffers.size() &&
        view->byteOffset <= model.buffers[size_t(view->buffer)].data.size() &&
        view->byteLength <= model.buffers[size_t(view->buffer)].data.size() - view->byteOffset &&
        view->byteLength <= size_t(std::numeric_limits<int>::max());
    if (!inside) {
      return refuse("image[" + to_string(index) + "]: buffer view " + to_string(image->bufferView) +
                    " lies outside its buffer");
    }
  }
  ImageHeader h;
  std::string why;
  if (!readImageHeader(bytes, size_t(std::max(size, 0)), h, why)) return refuse(who + ": " + why);
  const std::string declared = who + ": its " + h.format + " header declares " +
                               to_string(h.width) + "x" + to_string(h.height);
  if (h.width == 0 || h.height == 0) return refuse(declared);
  if (h.width > ctx.budget.imageSize || h.height > ctx.budget.imageSize) {
    return refuse(declared + ", past the load budget of " + to_string(ctx.budget.imageSize) +
                  " per side (raise it with LoadOptions::budget, or gloam --budget image-size=N)");
  }
  // tinygltf asks stb_image for 4 channels, of 16 bits where the PNG has them.
  const uint64_t decoded = uint64_t(h.width) * h.height * 4 * (h.bits / 8);
  if (!ctx.tryCharge(ctx.used.textureBytes, decoded, ctx.budget.textureBytes, "texture-bytes",
                     declared, why)) {
    return refuse(why);
  }
  if (!tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, nullptr)) {
    return false;
  }
  if (uint64_t(image->width) != h.width || uint64_t(image->height) != h.height) {
    return refuse(declared + " but decodes to " + to_string(image->width) + "x" +
                  to_string(image->height));
  }
  return true;
}

float clampNoted(Context& ctx, double v, double lo, double hi, const std::string& what) {
  if (v >= lo && v <= hi) return float(v);
  if (std::isnan(v)) return float(v);  // Scene::validate rejects it by name
  std::ostringstream s;
  s << what << " " << v << " is outside [" << lo << ", " << hi << "]; clamped";
  ctx.warn(s.str());
  return float(std::clamp(v, lo, hi));
}

float cappedNoted(Context& ctx, double v, double hi, const std::string& what) {
  if (!(v > hi)) return float(v);  // NaN, or negative: Scene::validate rejects it by name
  std::ostringstream s;
  s << what << " " << v << " is above " << hi << "; clamped";
  ctx.warn(s.str());
  return float(hi);
}

MaterialReader::MaterialReader(Context& ctx, const tinygltf::Model& model,
                               const std::string& tinyWarnings, Scene& scene)
    : ctx_(ctx), model_(model), tinyWarnings_(tinyWarnings), scene_(scene) {}

Material MaterialReader::material(size_t index) {
  const tinygltf::Material& g = model_.materials[index];
  const std::string where = label("material", index, g.name);
  // glTF gives most factors the range [0, 1] (spec 5.19-5.22); outside it they are clamped
  // with a note, so that a file cannot make the G-buffer or an AOV hold more than it can.
  const auto unit = [&](double v, const std::string& what) {
    return clampNoted(ctx_, v, 0.0, 1.0, where + ": " + what);
  };
  Material m;
  m.name = g.name;
  const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4) {
    for (int c = 0; c < 4; ++c) {
      m.baseColorFactor[c] = unit(pbr.baseColorFactor[c], "baseColorFactor[" + to_string(c) + "]");
    }
  }
  m.metallic = unit(pbr.metallicFactor, "metallicFactor");
  m.roughness = unit(pbr.roughnessFactor, "roughnessFactor");
  if (g.emissiveFactor.size() == 3) {
    for (int c = 0; c < 3; ++c) {
      m.emissiveFactor[c] = unit(g.emissiveFactor[c], "emissiveFactor[" + to_string(c) + "]");
    }
  }
  if (g.alphaMode == "MASK") {
    m.alphaMode = AlphaMode::Mask;
  } else if (g.alphaMode == "BLEND") {
    m.alphaMode = AlphaMode::Blend;
  } else if (g.alphaMode != "OPAQUE") {
    ctx_.warn(where + ": alphaMode '" + g.alphaMode + "' is not OPAQUE, MASK or BLEND; OPAQUE");
  }
  // No upper bound: a cutoff above 1 masks everything, as the spec allows.
  m.alphaCutoff = clampNoted(ctx_, g.alphaCutoff, 0.0, std::numeric_limits<float>::max(),
                             where + ": alphaCutoff");
  m.doubleSided = g.doubleSided;
  for (const auto& [name, value] : g.extensions) {
    if (name == "KHR_materials_emissive_strength") {
      // With emissiveFactor in [0, 1], this bounds the emissive layer by the HDR target's
      // largest value: 1e20 x 1e20 once wrote Inf there.
      m.emissiveStrength = float(number(value, "emissiveStrength", 1.0, 0.0, GLOAM_HDR_MAX,
                                        where + ": KHR_materials_emissive_strength"));
    } else if (name == "KHR_materials_transmission") {
      transmission(m, value, where);
      noteExtension(ctx_, name);  // read, not drawn: the warning says what that costs
    } else if (name == "KHR_materials_ior") {
      // ior 0 is no valid glass (the spec asks >= 1); above 10 nothing real is left to see.
      m.ior = float(number(value, "ior", 1.5, 1.0, 10.0, where + ": KHR_materials_ior"));
      noteExtension(ctx_, name);
    } else if (name == "KHR_materials_volume") {
      volume(m, value, where);
      noteExtension(ctx_, name);
    } else {
      noteExtension(ctx_, name);
    }
  }
  using Slot = TextureSlot;
  const auto uvOf = [&m](Slot slot) -> TextureTransform& { return m.uvTransforms[size_t(slot)]; };
  m.baseColorTexture = texture(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                               pbr.baseColorTexture.extensions, true, where, "baseColorTexture",
                               uvOf(Slot::BaseColor));
  m.metallicRoughnessTexture =
      texture(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
              pbr.metallicRoughnessTexture.extensions, false, where, "metallicRoughnessTexture",
              uvOf(Slot::MetallicRoughness));
  m.normalTexture =
      texture(g.normalTexture.index, g.normalTexture.texCoord, g.normalTexture.extensions, false,
              where, "normalTexture", uvOf(Slot::Normal));
  // Any scale is valid glTF; past +-1000 the perturbed normal is flat against the surface
  // anyway, and the shader's normalize() stays finite.
  m.normalScale = clampNoted(ctx_, g.normalTexture.scale, -kMaxNormalScale, kMaxNormalScale,
                             where + ": normalTexture.scale");
  m.occlusionTexture =
      texture(g.occlusionTexture.index, g.occlusionTexture.texCoord, g.occlusionTexture.extensions,
              false, where, "occlusionTexture", uvOf(Slot::Occlusion));
  m.occlusionStrength = unit(g.occlusionTexture.strength, "occlusionTexture.strength");
  m.emissiveTexture =
      texture(g.emissiveTexture.index, g.emissiveTexture.texCoord, g.emissiveTexture.extensions,
              true, where, "emissiveTexture", uvOf(Slot::Emissive));
  return m;
}

double MaterialReader::number(const tinygltf::Value& object, const char* key, double fallback,
                              double lo, double hi, const std::string& where) {
  if (!object.IsObject() || !object.Has(key)) return fallback;
  const tinygltf::Value& v = object.Get(key);
  if (!v.IsNumber()) {
    ctx_.warn(where + ": '" + key + "' is not a number; " + to_string(fallback) + " used");
    return fallback;
  }
  return clampNoted(ctx_, v.GetNumberAsDouble(), lo, hi, where + "." + key);
}

bool MaterialReader::numbers(const tinygltf::Value& object, const char* key, size_t n, double lo,
                             double hi, const std::string& where, float* out) {
  if (!object.IsObject() || !object.Has(key)) return false;
  const tinygltf::Value& v = object.Get(key);
  bool ok = v.IsArray() && v.ArrayLen() == n;
  for (size_t i = 0; ok && i < n; ++i) ok = v.Get(int(i)).IsNumber();
  if (!ok) {
    ctx_.warn(where + ": '" + key + "' is not an array of " + to_string(n) +
              " numbers; the default is used");
    return false;
  }
  for (size_t i = 0; i < n; ++i)
    out[i] = clampNoted(ctx_, v.Get(int(i)).GetNumberAsDouble(), lo, hi,
                        where + "." + key + "[" + to_string(i) + "]");
  return true;
}

void MaterialReader::transmission(Material& m, const tinygltf::Value& e, const std::string& where) {
  const std::string at = where + ": KHR_materials_transmission";
  m.transmission = float(number(e, "transmissionFactor", 0.0, 0.0, 1.0, at));
  if (e.IsObject() && e.Has("transmissionTexture"))
    m.transmissionTexture =
        textureInfo(e.Get("transmissionTexture"), false, where, "transmissionTexture",
                    m.uvTransforms[size_t(TextureSlot::Transmission)]);
}

void MaterialReader::volume(Material& m, const tinygltf::Value& e, const std::string& where) {
  const std::string at = where + ": KHR_materials_volume";
  // Mesh units; past 1e6 no screen-space refraction stays on screen anyway.
  m.thickness = float(number(e, "thicknessFactor", 0.0, 0.0, 1e6, at));
  // Absent is infinite (no attenuation): 0 here; a positive distance is kept.
  m.attenuationDistance =
      float(number(e, "attenuationDistance", 0.0, 0.0, std::numeric_limits<float>::max(), at));
  float c[3];
  if (numbers(e, "attenuationColor", 3, 0.0, 1.0, at, c)) m.attenuationColor = {c[0], c[1], c[2]};
  if (e.IsObject() && e.Has("thicknessTexture"))
    ctx_.warnOnce("thicknessTexture", at + ": thicknessTexture is ignored; thicknessFactor is the "
                                           "thickness everywhere");
}

int32_t MaterialReader::textureInfo(const tinygltf::Value& info, bool srgb,
                                    const std::string& where, const char* slot,
                                    TextureTransform& uv) {
  const std::string use = where + " " + slot;
  if (!info.IsObject() || !info.Has("index") || !info.Get("index").IsInt()) {
    ctx_.warn(use + ": no integer 'index'; the texture is ignored");
    return -1;
  }
  const int index = info.Get("index").GetNumberAsInt();
  int texCoord = 0;
  if (info.Has("texCoord")) {
    if (!info.Get("texCoord").IsInt()) {
      ctx_.warn(use + ": 'texCoord' is not an integer; the texture is ignored");
      return -1;
    }
    texCoord = info.Get("texCoord").GetNumberAsInt();
  }
  tinygltf::ExtensionMap extensions;
  if (info.Has("extensions") && info.Get("extensions").IsObject()) {
    const tinygltf::Value& ext = info.Get("extensions");
    for (const std::string& k : ext.Keys()) extensions[k] = ext.Get(k);
  }
  if (index < 0) {
    ctx_.warn(use + ": negative texture index " + to_string(index) + "; ignored");
    return -1;
  }
  return texture(index, texCoord, extensions, srgb, where, slot, uv);
}

void MaterialReader::transform(const tinygltf::Value& e, const std::string& use, int& texCoord,
                               TextureTransform& uv) {
  const std::string at = use + ": KHR_texture_transform";
  // Any finite value is valid; past 1e6 texture coordinates lose all float precision.
  float v[2];
  if (numbers(e, "offset", 2, -1e6, 1e6, at, v)) uv.offset = {v[0], v[1]};
  if (numbers(e, "scale", 2, -1e6, 1e6, at, v)) uv.scale = {v[0], v[1]};
  uv.rotation = float(number(e, "rotation", 0.0, -1e6, 1e6, at));
  if (e.IsObject() && e.Has("texCoord")) {
    if (e.Get("texCoord").IsInt())
      texCoord = e.Get("texCoord").GetNumberAsInt();  // overrides the textureInfo's
    else
      ctx_.warn(at + ": 'texCoord' is not an integer; ignored");
  }
}

int32_t MaterialReader::texture(int index, int texCoord, const tinygltf::ExtensionMap& extensions,
                                bool srgb, const std::string& where, const char* slot,
                                TextureTransform& uv) {
  if (index < 0) return -1;
  const std::string use = where + " " + slot;
  if (static_cast<size_t>(index) >= model_.textures.size()) {
    ctx_.fail(use + ": texture " + to_string(index) + " out of range (file has " +
              to_string(model_.textures.size()) + " textures)");
  }
  for (const auto& [name, value] : extensions) {
    if (name == "KHR_texture_transform")
      transform(value, use, texCoord, uv);
    else
      noteExtension(ctx_, name);
  }
  if (texCoord != 0 && texCoord != 1) {
    ctx_.warn(use + " uses TEXCOORD_" + to_string(texCoord) +
              "; only TEXCOORD_0 and TEXCOORD_1 are supported, so the texture is ignored");
    uv = TextureTransform{};
    return -1;
  }
  uv.texCoord = uint32_t(texCoord);
  const tinygltf::Texture& t = model_.textures[size_t(index)];
  const std::string textureName = label("texture", size_t(index), t.name);
  for (const auto& extension : t.extensions) noteExtension(ctx_, extension.first);
  if (t.source < 0) {
    ctx_.warn(use + ": " + textureName + " has no PNG/JPEG source; ignored");
    return -1;
  }
  if (static_cast<size_t>(t.source) >= model_.images.size()) {
    ctx_.fail(textureName + " (" + use + "): image " + to_string(t.source) +
              " out of range (file has " + to_string(model_.images.size()) + " images)");
  }
  const auto key = std::make_tuple(t.source, srgb, t.sampler);
  if (const auto it = textures_.find(key); it != textures_.end()) return it->second;

  const tinygltf::Image& image = model_.images[size_t(t.source)];
  const std::string imageName =
      label("image", size_t(t.source), image.name.empty() ? image.uri : image.name);
  if (image.image.empty()) {
    // tinygltf only warns about an image file it cannot read; its note says why.
    std::string why;
    for (const std::string& l : lines(tinyWarnings_)) {
      const bool about = l.find("image[" + to_string(t.source) + "]") != std::string::npos ||
                         (!image.uri.empty() && l.find(image.uri) != std::string::npos);
      if (about) why += (why.empty() ? "" : "; ") + l;
    }
    ctx_.fail(imageName + " (" + use + "): no pixel data" +
              (why.empty() ? std::string() : " (tinygltf: " + why + ")"));
  }
  // Every (image, colour space, sampler) is its own RGBA8 copy, so a thousand samplers on
  // one large image are charged a thousand times.
  ctx_.charge(ctx_.used.texels, uint64_t(image.width) * uint64_t(image.height), ctx_.budget.texels,
              "texels", imageName + " (" + use + ")");
  Texture out;
  out.name = image.name.empty() ? image.uri : image.name;
  out.srgb = srgb;
  std::string why;
  if (!toRgba8(image.image, image.width, image.height, image.component, image.bits, out.rgba,
               why)) {
    ctx_.fail(imageName + " (" + use + "): " + why);
  }
  out.width = uint32_t(image.width);
  out.height = uint32_t(image.height);
  out.range = measureRange(out);
  if (t.sampler >= 0) {
    if (static_cast<size_t>(t.sampler) >= model_.samplers.size())
      ctx_.fail(textureName + " (" + use + "): sampler " + to_string(t.sampler) +
                " out of range (file has " + to_string(model_.samplers.size()) + " samplers)");
    const tinygltf::Sampler& smp = model_.samplers[size_t(t.sampler)];
    // GL enums as glTF spells them: 33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT, 9728
    // NEAREST, 9984/9986 NEAREST_MIPMAP_*; anything else is the default (repeat, linear).
    const auto wrap = [](int w) {
      return w == 33071   ? TextureWrap::ClampToEdge
             : w == 33648 ? TextureWrap::MirroredRepeat
                          : TextureWrap::Repeat;
    };
    out.wrapU = wrap(smp.wrapS);
    out.wrapV = wrap(smp.wrapT);
    out.magNearest = smp.magFilter == 9728;
    out.minNearest = smp.minFilter == 9728 || smp.minFilter == 9984 || smp.minFilter == 9986;
  }
  scene_.textures.push_back(std::move(out));
  const int32_t created = int32_t(scene_.textures.size() - 1);
  textures_.emplace(key, created);
  return created;
}

}  // namespace gloam::gltf
