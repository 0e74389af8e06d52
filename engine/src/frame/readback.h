#pragma once
#include <cstdint>
#include <vector>

#include "gloam/frame.hpp"
#include "gloam/scene.hpp"

namespace gloam::readback {

// Decoders from the raw bytes of G-buffer images to AOVs (CPU side of docs/gbuffer.md).
// Kept separate from the renderer so unit tests can check them without a GPU.
ImageData albedo(const uint8_t* rgba8srgb, uint32_t w, uint32_t h);
// `depth` (raw reversed-Z) marks sky pixels, whose normal is written as 0.
ImageData normal(const int16_t* rg16snorm, const float* depth, uint32_t w, uint32_t h);
ImageData roughness(const uint8_t* rgba8, uint32_t w, uint32_t h);
ImageData metallic(const uint8_t* rgba8, uint32_t w, uint32_t h);
// The high-precision layout: RGBA16_UNORM colour and material, RG32F octahedral normal.
ImageData albedo16(const uint16_t* rgba16srgb, uint32_t w, uint32_t h);
ImageData normalF32(const float* rg32f, const float* depth, uint32_t w, uint32_t h);
ImageData roughness16(const uint16_t* rgba16, uint32_t w, uint32_t h);
ImageData metallic16(const uint16_t* rgba16, uint32_t w, uint32_t h);
// Linear view depth (metres along -Z); 0 where nothing was drawn (reversed-Z clear value).
ImageData depth(const float* d32, uint32_t w, uint32_t h, float zNear, float zFar,
                bool ortho = false);
// RGBA16F or RGBA32F pixels to float RGBA; `layer` "" for beauty.
ImageData hdr(const void* pixels, bool is32, uint32_t w, uint32_t h, const std::string& layer,
              std::vector<std::string> channels);

// The first channel of 16-bit float pixels of `stride` channels (the AO images: R16F, or the
// accumulated AO's RG16F) as a single-channel layer `layer`.Y.
ImageData scalar16f(const void* pixels, uint32_t w, uint32_t h, const std::string& layer,
                    uint32_t stride = 1);

// The `lights` AOV: each pixel holds the number of lights in its tile's list.
ImageData tileLights(const TileLists& tiles, uint32_t w, uint32_t h);

float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace gloam::readback
