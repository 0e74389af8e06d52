#include <gtest/gtest.h>

#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "gloam/error.hpp"
#include "gloam/exr.hpp"

namespace fs = std::filesystem;

namespace gloam {
namespace {

// Odd on both axes so a row/column stride mix-up cannot cancel out.
constexpr uint32_t kWidth = 7;
constexpr uint32_t kHeight = 5;
constexpr float kDepthValue = 12345.678f;  // not representable in half: must stay float

// A value per (layer seed, pixel, channel) that differs everywhere, mixing values half
// cannot hold exactly (0.1 steps) with large ones near the top of the half range.
float sample(float seed, uint32_t x, uint32_t y, uint32_t c) {
  if (x == 0 && y == 0) return 0.1f;
  if (x == kWidth - 1 && y == kHeight - 1) return 60000.0f;
  return seed + 0.1f * float(x) + 1.7f * float(y) + 0.013f * float(c);
}

ImageData makeImage(std::string layer, std::vector<std::string> channels, PixelType type,
                    float seed) {
  ImageData image;
  image.layer = std::move(layer);
  image.width = kWidth;
  image.height = kHeight;
  image.channels = std::move(channels);
  image.type = type;
  image.pixels.resize(size_t(kWidth) * kHeight * image.channels.size());
  for (uint32_t y = 0; y < kHeight; ++y) {
    for (uint32_t x = 0; x < kWidth; ++x) {
      for (uint32_t c = 0; c < image.channels.size(); ++c) {
        image.pixels[(size_t(y) * kWidth + x) * image.channels.size() + c] = sample(seed, x, y, c);
      }
    }
  }
  return image;
}

Frame makeFrame() {
  Frame frame;
  frame.width = kWidth;
  frame.height = kHeight;
  frame.beauty = makeImage("", {"R", "G", "B", "A"}, PixelType::Half, 1.0f);
  frame.aovs[Aov::Albedo] = makeImage("albedo", {"R", "G", "B"}, PixelType::Half, 0.25f);
  ImageData depth = makeImage("depth", {"Z"}, PixelType::Float, 2.0f);
  depth.pixels[size_t(2) * kWidth + 3] = kDepthValue;  // pixel (3, 2)
  frame.aovs[Aov::Depth] = std::move(depth);
  frame.aovs[Aov::Normal] = makeImage("normal", {"X", "Y", "Z"}, PixelType::Half, -0.5f);
  return frame;
}

class ExrTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("gloam-exr-test-" + std::to_string(::getpid()) + "-" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

std::string fullName(const ImageData& image, const std::string& channel) {
  return image.layer.empty() ? channel : image.layer + "." + channel;
}

// Every channel of `image` is in `read` with the right stored type and values: exact for
// float, within half rounding (11-bit mantissa, relative error <= 2^-11) for half.
void expectLayer(const ExrImage& read, const ImageData& image) {
  for (uint32_t c = 0; c < image.channels.size(); ++c) {
    const std::string name = fullName(image, image.channels[c]);
    ASSERT_TRUE(read.has(name)) << name;
    EXPECT_EQ(read.channels.at(name).type, image.type) << name;
    for (uint32_t y = 0; y < image.height; ++y) {
      for (uint32_t x = 0; x < image.width; ++x) {
        const float expected = image.at(x, y, c);
        const float got = read.at(name, x, y);
        if (image.type == PixelType::Float) {
          EXPECT_EQ(got, expected) << name << " at " << x << "," << y;
        } else {
          EXPECT_NEAR(got, expected, std::abs(expected) * 1e-3f + 1e-6f)
              << name << " at " << x << "," << y;
        }
      }
    }
  }
}

TEST_F(ExrTest, FrameRoundTripKeepsNamesTypesAndValues) {
  const Frame frame = makeFrame();
  const std::string path = file("frame.exr");
  writeExr(path, frame, AovSet::of({Aov::Beauty, Aov::Albedo, Aov::Depth, Aov::Normal}));

  const ExrImage read = readExr(path);
  EXPECT_EQ(read.width, kWidth);
  EXPECT_EQ(read.height, kHeight);
  for (const char* name : {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "depth.Z",
                           "normal.X", "normal.Y", "normal.Z"}) {
    EXPECT_TRUE(read.has(name)) << name;
  }
  EXPECT_EQ(read.channels.size(), 11u);
  EXPECT_EQ(read.channels.at("depth.Z").type, PixelType::Float);
  EXPECT_EQ(read.channels.at("R").type, PixelType::Half);
  EXPECT_EQ(read.channels.at("albedo.G").type, PixelType::Half);

  expectLayer(read, frame.beauty);
  for (const auto& [aov, image] : frame.aovs) expectLayer(read, image);

  // The spot values, spelled out: 0.1 is rounded by half, float depth is exact.
  EXPECT_NE(read.at("R", 0, 0), 0.1f);
  EXPECT_NEAR(read.at("R", 0, 0), 0.1f, 1e-4f);
  EXPECT_NEAR(read.at("G", kWidth - 1, kHeight - 1), 60000.0f, 60000.0f * 1e-3f);
  EXPECT_EQ(read.at("depth.Z", 3, 2), kDepthValue);
}

TEST_F(ExrTest, AovSetFiltersLayers) {
  const Frame frame = makeFrame();
  const std::string path = file("filtered.exr");
  writeExr(path, frame, AovSet::of({Aov::Beauty, Aov::Albedo, Aov::Depth}));

  const ExrImage read = readExr(path);
  EXPECT_TRUE(read.has("R"));
  EXPECT_TRUE(read.has("albedo.R"));
  EXPECT_TRUE(read.has("depth.Z"));
  EXPECT_FALSE(read.has("normal.X"));
  EXPECT_FALSE(read.has("normal.Y"));
  EXPECT_FALSE(read.has("normal.Z"));
  EXPECT_EQ(read.channels.size(), 8u);
}

TEST_F(ExrTest, BeautyEntryInAovMapIsNotWrittenTwice) {
  Frame frame = makeFrame();
  frame.aovs[Aov::Beauty] = frame.beauty;
  const std::string path = file("beauty-twice.exr");
  writeExr(path, frame, AovSet::of({Aov::Beauty, Aov::Albedo}));
  const ExrImage read = readExr(path);
  EXPECT_EQ(read.channels.size(), 7u);  // R,G,B,A + albedo.R,G,B
}

TEST_F(ExrTest, LayerListUsesBareNamesForEmptyLayer) {
  const ImageData bare = makeImage("", {"Y"}, PixelType::Float, 3.0f);
  const ImageData ao = makeImage("ao", {"Y"}, PixelType::Half, 0.5f);
  const std::string path = file("layers.exr");
  writeExr(path, std::vector<const ImageData*>{&bare, &ao});

  const ExrImage read = readExr(path);
  EXPECT_EQ(read.channels.size(), 2u);
  expectLayer(read, bare);
  expectLayer(read, ao);
}

TEST_F(ExrTest, MismatchedSizesNameTheLayer) {
  const ImageData beauty = makeImage("", {"R", "G", "B", "A"}, PixelType::Half, 1.0f);
  ImageData albedo = makeImage("albedo", {"R", "G", "B"}, PixelType::Half, 0.0f);
  albedo.width = kWidth + 1;
  albedo.pixels.resize(size_t(albedo.width) * kHeight * 3);
  const std::string path = file("mismatch.exr");
  try {
    writeExr(path, std::vector<const ImageData*>{&beauty, &albedo});
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("albedo"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(ExrTest, ZeroSizeImageThrows) {
  Frame frame;
  frame.beauty.channels = {"R", "G", "B", "A"};
  EXPECT_THROW(writeExr(file("empty.exr"), frame, AovSet::of({Aov::Beauty})), Error);
}

TEST_F(ExrTest, MissingChannelThrows) {
  const ImageData bare = makeImage("", {"Y"}, PixelType::Half, 0.0f);
  const std::string path = file("one.exr");
  writeExr(path, std::vector<const ImageData*>{&bare});
  const ExrImage read = readExr(path);
  EXPECT_THROW(read.at("R", 0, 0), Error);
}

TEST_F(ExrTest, ReadingMissingFileNamesThePath) {
  const std::string path = file("does-not-exist.exr");
  try {
    readExr(path);
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(ExrTest, ReadingGarbageFileThrows) {
  const std::string path = file("garbage.exr");
  std::ofstream(path) << "this is not an EXR file";
  EXPECT_THROW(readExr(path), Error);
}

TEST_F(ExrTest, WritingToMissingDirectoryNamesThePath) {
  const std::string path = "/nonexistent-dir/x.exr";
  try {
    writeExr(path, makeFrame(), AovSet::of({Aov::Beauty}));
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(ExrTest, FindLooksUpBeautyAndAovs) {
  const Frame frame = makeFrame();
  EXPECT_EQ(frame.find(Aov::Beauty), &frame.beauty);
  EXPECT_EQ(frame.find(Aov::Albedo), &frame.aovs.at(Aov::Albedo));
  EXPECT_EQ(frame.find(Aov::Emissive), nullptr);
}

TEST_F(ExrTest, PngStartsWithSignature) {
  constexpr uint32_t w = 3, h = 2;
  std::vector<uint8_t> rgba(size_t(w) * h * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = uint8_t(i * 11);
  const std::string path = file("out.png");
  writePng(path, w, h, rgba);

  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 8> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  ASSERT_EQ(in.gcount(), 8);
  const std::array<unsigned char, 8> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(head, signature);
}

TEST_F(ExrTest, PngToUnwritablePathNamesThePath) {
  const std::string path = "/nonexistent-dir/x.png";
  try {
    writePng(path, 1, 1, std::vector<uint8_t>(4, 255));
    FAIL() << "expected gloam::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST_F(ExrTest, PngSizeMismatchThrows) {
  EXPECT_THROW(writePng(file("bad.png"), 2, 2, std::vector<uint8_t>(4)), Error);
}

}  // namespace
}  // namespace gloam
