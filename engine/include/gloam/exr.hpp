#pragma once
#include <map>
#include <string>
#include <vector>

#include "frame.hpp"

namespace gloam {

// Writes beauty as R,G,B,A and every AOV in `aovs` that the frame holds as layer.channel
// (half for colour, float for depth). Throws gloam::Error naming the path on failure.
void writeExr(const std::string& path, const Frame& frame, AovSet aovs = AovSet::all());
void writeExr(const std::string& path, const std::vector<const ImageData*>& layers);

// Writes the tonemapped beauty. Throws gloam::Error naming the path on failure.
void writePng(const std::string& path, uint32_t width, uint32_t height,
              const std::vector<uint8_t>& rgba8);

struct ExrChannel {
  PixelType type = PixelType::Half;
  std::vector<float> pixels;  // width * height, row 0 = top
};

// Every channel of an EXR file by its full name ("R", "albedo.G", "depth.Z").
struct ExrImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::map<std::string, ExrChannel> channels;
  bool has(const std::string& name) const { return channels.count(name) != 0; }
  float at(const std::string& name, uint32_t x, uint32_t y) const;
};

ExrImage readExr(const std::string& path);

}  // namespace gloam
