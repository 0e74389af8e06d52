#include <gtest/gtest.h>

#include "gloam/error.hpp"
#include "gloam/settings.hpp"

using namespace gloam;

TEST(Settings, AovNamesRoundTrip) {
  for (uint32_t i = 0; i < uint32_t(Aov::Count); ++i) {
    auto parsed = parseAov(toString(Aov(i)));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, Aov(i));
  }
  EXPECT_FALSE(parseAov("Albedo"));  // names are lower case, as in the EXR layers
}

TEST(Settings, AovListParsing) {
  AovSet s = parseAovList("albedo,depth");
  EXPECT_TRUE(s.has(Aov::Beauty));
  EXPECT_TRUE(s.has(Aov::Albedo));
  EXPECT_TRUE(s.has(Aov::Depth));
  EXPECT_FALSE(s.has(Aov::Normal));
  EXPECT_TRUE(parseAovList("all").bits & AovSet::kAllAvailable);
  EXPECT_EQ(parseAovList("").list().size(), 1u);
  try {
    parseAovList("albedo,bogus");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown AOV 'bogus'"), std::string::npos);
  }
}

TEST(Settings, PresetsAndModes) {
  EXPECT_EQ(parsePreset("fast"), Preset::Fast);
  EXPECT_EQ(parsePreset("reference"), Preset::Reference);
  EXPECT_FALSE(parsePreset("ultra"));
  EXPECT_EQ(parseLightingMode("tiled"), LightingMode::Tiled);
  EXPECT_EQ(toString(LightingMode::Forward), "forward");
}

TEST(Settings, ValidateNamesTheBadSize) {
  Settings s;
  s.width = 0;
  try {
    validate(s, 16384);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("0x720"), std::string::npos) << e.what();
  }
  s.width = 20000;
  EXPECT_THROW(validate(s, 16384), Error);
  s.width = 1920;
  EXPECT_NO_THROW(validate(s, 16384));
}
