#include "gloam/exr.hpp"

#include <ImathBox.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <half.h>

#include <cstdint>
#include <exception>
#include <set>
#include <string_view>

#include "gloam/error.hpp"
#include "gloam/output.hpp"

namespace gloam {
namespace {

// An image to write and the layer prefix its channels get. The prefix is kept apart from
// ImageData::layer so that the beauty is always written bare, whatever its layer says.
struct LayerRef {
  std::string prefix;
  const ImageData* image;
};

std::string describeLayer(const std::string& prefix) {
  return prefix.empty() ? std::string("beauty") : "'" + prefix + "'";
}

[[noreturn]] void writeFailure(const std::string& path, const std::string& why) {
  throw Error("cannot write EXR '" + path + "': " + why);
}

[[noreturn]] void readFailure(const std::string& path, const std::string& why) {
  throw Error("cannot read EXR '" + path + "': " + why);
}

// Checks sizes and names before OpenEXR sees anything, so the message names the layer at
// fault rather than whatever OpenEXR would report (or silently write) later.
void validateLayers(const std::string& path, const std::vector<LayerRef>& layers) {
  if (layers.empty()) writeFailure(path, "no layers to write");
  const uint32_t width = layers.front().image->width;
  const uint32_t height = layers.front().image->height;
  std::set<std::string> names;
  for (const LayerRef& layer : layers) {
    const ImageData& image = *layer.image;
    const std::string what = describeLayer(layer.prefix);
    if (image.width == 0 || image.height == 0) {
      writeFailure(path, "layer " + what + " has zero size (" + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + ")");
    }
    if (image.width != width || image.height != height) {
      writeFailure(path, "layer " + what + " is " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + " but the file is " +
                             std::to_string(width) + "x" + std::to_string(height) +
                             " (all layers must have the same size)");
    }
    if (image.channels.empty()) writeFailure(path, "layer " + what + " has no channels");
    const size_t expected = size_t(image.width) * image.height * image.channels.size();
    if (image.pixels.size() != expected) {
      writeFailure(path, "layer " + what + " holds " + std::to_string(image.pixels.size()) +
                             " values, expected " + std::to_string(expected));
    }
    for (const std::string& channel : image.channels) {
      if (channel.empty()) writeFailure(path, "layer " + what + " has an unnamed channel");
      const std::string name = layer.prefix.empty() ? channel : layer.prefix + "." + channel;
      if (!names.insert(name).second) writeFailure(path, "duplicate channel '" + name + "'");
    }
  }
  // OpenEXR stores the size as int.
  if (width > uint32_t(INT32_MAX) || height > uint32_t(INT32_MAX)) {
    writeFailure(path, "image is too large");
  }
}

void writeLayers(const std::string& path, const std::vector<LayerRef>& layers) {
  validateLayers(path, layers);
  const int width = int(layers.front().image->width);
  const int height = int(layers.front().image->height);
  const size_t pixelCount = size_t(width) * size_t(height);

  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer frameBuffer;
    // De-interleaved copies in the stored type, alive until writePixels() has read them.
    // Converting here keeps the half rounding explicit. Moving an inner vector when the outer
    // one grows keeps its buffer, so the slice pointers stay valid.
    std::vector<std::vector<half>> halfPlanes;
    std::vector<std::vector<float>> floatPlanes;
    for (const LayerRef& layer : layers) {
      const ImageData& image = *layer.image;
      const size_t stride = image.channels.size();
      for (size_t c = 0; c < stride; ++c) {
        const std::string name =
            layer.prefix.empty() ? image.channels[c] : layer.prefix + "." + image.channels[c];
        if (image.type == PixelType::Half) {
          std::vector<half>& plane = halfPlanes.emplace_back(pixelCount);
          for (size_t i = 0; i < pixelCount; ++i) plane[i] = half(image.pixels[i * stride + c]);
          header.channels().insert(name, Imf::Channel(Imf::HALF));
          frameBuffer.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(plane.data()),
                                              sizeof(half), sizeof(half) * size_t(width)));
        } else {
          std::vector<float>& plane = floatPlanes.emplace_back(pixelCount);
          for (size_t i = 0; i < pixelCount; ++i) plane[i] = image.pixels[i * stride + c];
          header.channels().insert(name, Imf::Channel(Imf::FLOAT));
          frameBuffer.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.data()),
                                              sizeof(float), sizeof(float) * size_t(width)));
        }
      }
    }

    // Encoded in memory, then written as a whole (gloam/output.hpp): OpenEXR writing the
    // target itself left a truncated file in place of a good one when the disk filled up.
    Imf::StdOSStream stream;
    {
      Imf::OutputFile file(stream, header);
      file.setFrameBuffer(frameBuffer);
      file.writePixels(height);
    }  // the destructor writes the line offset table
    writeFileAtomically(path, stream.str(), "EXR");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    // Iex::BaseExc derives from std::exception; an unwritable directory lands here too.
    writeFailure(path, e.what());
  }
}

}  // namespace

void writeExr(const std::string& path, const Frame& frame, AovSet aovs) {
  std::vector<LayerRef> layers;
  layers.push_back({"", &frame.beauty});
  for (const auto& [aov, image] : frame.aovs) {
    // The beauty is already the bare R,G,B,A channels; writing it again would collide.
    if (aov == Aov::Beauty || !aovs.has(aov)) continue;
    layers.push_back({image.layer.empty() ? std::string(toString(aov)) : image.layer, &image});
  }
  writeLayers(path, layers);
}

void writeExr(const std::string& path, const std::vector<const ImageData*>& layers) {
  std::vector<LayerRef> refs;
  refs.reserve(layers.size());
  for (size_t i = 0; i < layers.size(); ++i) {
    if (layers[i] == nullptr) writeFailure(path, "layer #" + std::to_string(i) + " is null");
    refs.push_back({layers[i]->layer, layers[i]});
  }
  writeLayers(path, refs);
}

float ExrImage::at(const std::string& name, uint32_t x, uint32_t y) const {
  auto it = channels.find(name);
  if (it == channels.end()) throw Error("EXR image has no channel '" + name + "'");
  if (x >= width || y >= height) {
    throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                std::to_string(width) + "x" + std::to_string(height) + " EXR image");
  }
  return it->second.pixels[size_t(y) * width + x];
}

ExrImage readExr(const std::string& path) {
  ExrImage result;
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dataWindow = file.header().dataWindow();
    const int64_t width = int64_t(dataWindow.max.x) - dataWindow.min.x + 1;
    const int64_t height = int64_t(dataWindow.max.y) - dataWindow.min.y + 1;
    if (width <= 0 || height <= 0) readFailure(path, "empty data window");
    result.width = uint32_t(width);
    result.height = uint32_t(height);

    Imf::FrameBuffer frameBuffer;
    const Imf::ChannelList& list = file.header().channels();
    for (auto it = list.begin(); it != list.end(); ++it) {
      const Imf::Channel& channel = it.channel();
      // ExrChannel is one value per pixel; subsampled (chroma) channels would need resampling.
      if (channel.xSampling != 1 || channel.ySampling != 1) {
        readFailure(path, std::string("channel '") + it.name() + "' is subsampled");
      }
      ExrChannel& out = result.channels[it.name()];
      // UINT has no PixelType; it is read as float, which is also what it becomes here.
      out.type = channel.type == Imf::HALF ? PixelType::Half : PixelType::Float;
      out.pixels.assign(size_t(width) * size_t(height), 0.0f);
      // Slice::Make offsets the base by the data window origin without forming an
      // out-of-range pointer, so files whose data window does not start at (0,0) read right.
      frameBuffer.insert(it.name(), Imf::Slice::Make(Imf::FLOAT, out.pixels.data(), dataWindow));
    }
    file.setFrameBuffer(frameBuffer);
    file.readPixels(dataWindow.min.y, dataWindow.max.y);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    readFailure(path, e.what());
  }
  return result;
}

}  // namespace gloam
