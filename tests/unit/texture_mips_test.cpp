// CPU mip chains (issue 20, engine/src/scene/texture_mips.h): coverage-preserving alpha mips
// for alpha-tested textures and normal maps whose mips store the mean normal's length.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scene/texture_mips.h"

using namespace gloam;

namespace {

// A grille of alpha-tested holes: 16-texel cells, each with a square hole (alpha 0) whose side
// varies from cell to cell (2..13 texels in steps of 0.1, a hash of the cell), so minified levels still
// hold a spread of alphas; the rest is opaque, and edge texels hold the share of them the
// hole leaves (an antialiased mask, as painted or baked ones are).
Texture grille(uint32_t size) {
  Texture t;
  t.name = "grille";
  t.width = t.height = size;
  t.srgb = true;
  t.rgba.resize(size_t(size) * size * 4);
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      const uint32_t cx = x / 16, cy = y / 16;
      const float side = 2.0f + 0.1f * float((cx * 37 + cy * 91 + (cx * cy) % 7) % 111);
      const float fx = std::clamp(side - float(x % 16), 0.0f, 1.0f);
      const float fy = std::clamp(side - float(y % 16), 0.0f, 1.0f);
      uint8_t* p = &t.rgba[(size_t(y) * size + x) * 4];
      p[0] = 200;
      p[1] = 120;
      p[2] = 40;
      p[3] = uint8_t(std::lround((1.0f - fx * fy) * 255.0f));
    }
  t.range = measureRange(t);
  return t;
}

}  // namespace

// Coverage at levels 0..6 (512 -> 8x8) stays within 2 % of level 0 with coverage-preserving
// mips (the bisection's resolution at level 6 is one texel in 64: 1.6 %); plain averaging
// drifts by more than 10 % at some level (the holes close as their alpha rises above the
// cutoff, then the grille vanishes).
TEST(TextureMips, CoveragePreservingAlphaKeepsLevelZeroCoverage) {
  const Texture t = grille(512);
  const float cutoff = 0.5f;
  const std::vector<MipLevel> kept = buildMips(t, {cutoff, false});
  const std::vector<MipLevel> plain = buildMips(t, {});
  ASSERT_EQ(kept.size(), 10u);
  ASSERT_EQ(plain.size(), 10u);
  const double c0 = alphaCoverage(kept[0], cutoff);
  EXPECT_GT(c0, 0.4);
  EXPECT_LT(c0, 0.9);
  double worstPlain = 0.0;
  for (size_t m = 0; m <= 6; ++m) {
    const double ck = alphaCoverage(kept[m], cutoff), cp = alphaCoverage(plain[m], cutoff);
    std::printf("level %zu (%ux%u): coverage %.4f kept, %.4f plain (level 0: %.4f)\n", m,
                kept[m].width, kept[m].height, ck, cp, c0);
    EXPECT_NEAR(ck, c0, 0.02) << "level " << m;
    worstPlain = std::max(worstPlain, std::abs(cp - c0));
  }
  EXPECT_GT(worstPlain, 0.1) << "plain mips should drift (the test would not show the fix)";
  // Colour is untouched by the alpha scale: both chains average it alike.
  for (size_t m = 0; m < kept.size(); ++m)
    for (size_t i = 0; i < kept[m].rgba.size(); i += 4)
      for (size_t c = 0; c < 3; ++c) ASSERT_EQ(kept[m].rgba[i + c], plain[m].rgba[i + c]);
}

// sRGB colour averages in linear light (black and white average to sRGB 188, not 128);
// alpha averages linearly; sizes follow Vulkan's max(size >> m, 1) down to 1x1.
TEST(TextureMips, BoxChainAveragesInLinearLight) {
  Texture t;
  t.name = "bw";
  t.width = 4;
  t.height = 2;
  t.srgb = true;
  t.rgba.assign(4 * 2 * 4, 0);
  for (size_t i = 0; i < 8; ++i) {
    const uint8_t v = (i % 2) ? 255 : 0;
    t.rgba[4 * i] = t.rgba[4 * i + 1] = t.rgba[4 * i + 2] = v;
    t.rgba[4 * i + 3] = v;
  }
  const std::vector<MipLevel> mips = buildMips(t, {});
  ASSERT_EQ(mips.size(), 3u);
  EXPECT_EQ(mips[1].width, 2u);
  EXPECT_EQ(mips[1].height, 1u);
  EXPECT_EQ(mips[2].width, 1u);
  EXPECT_EQ(mips[2].height, 1u);
  for (const MipLevel* l : {&mips[1], &mips[2]}) {
    EXPECT_EQ(l->rgba[0], 188);
    EXPECT_EQ(l->rgba[3], 128);
  }
}

// A normal map of alternating +-30 degree tilts: level 0 stores length 1 (255), level 1
// (each texel two of each) the mean's length cos 30 degrees, with the mean (flat) in RGB.
TEST(TextureMips, NormalMipsStoreTheMeanNormalLength) {
  Texture t;
  t.name = "bumps";
  t.width = t.height = 8;
  t.srgb = false;
  t.rgba.resize(8 * 8 * 4);
  const float s = std::sin(0.5236f), c = std::cos(0.5236f);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x) {
      const float nx = (x % 2) ? s : -s;
      uint8_t* p = &t.rgba[(y * 8 + x) * 4];
      p[0] = uint8_t(std::lround((nx * 0.5f + 0.5f) * 255.0f));
      p[1] = 128;
      p[2] = uint8_t(std::lround((c * 0.5f + 0.5f) * 255.0f));
      p[3] = 7;  // glTF leaves a normal map's alpha undefined: replaced
    }
  const std::vector<MipLevel> mips = buildMips(t, {-1.0f, true});
  ASSERT_EQ(mips.size(), 4u);
  for (size_t i = 0; i < 64; ++i) EXPECT_EQ(mips[0].rgba[4 * i + 3], 255);
  for (size_t m = 1; m < mips.size(); ++m) {
    const double len = mips[m].rgba[3] / 255.0;
    EXPECT_NEAR(len, c, 1.5 / 255.0) << "level " << m;
    EXPECT_NEAR(mips[m].rgba[0], 128, 1) << "level " << m;  // the mean has no x tilt
  }
}
