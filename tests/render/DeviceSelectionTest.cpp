#include <warpvis/egl/EglContext.h>

#include <gtest/gtest.h>

#include <cstdlib>

namespace warpvis::egl {
namespace {

TEST(DeviceSelectionTest, ParsesNamesAndIndices) {
  using Mode = DeviceSelection::Mode;
  EXPECT_EQ(DeviceSelection::parse("auto")->mode, Mode::Auto);
  EXPECT_EQ(DeviceSelection::parse("")->mode, Mode::Auto);
  EXPECT_EQ(DeviceSelection::parse("hardware")->mode, Mode::Hardware);
  EXPECT_EQ(DeviceSelection::parse("gpu")->mode, Mode::Hardware);
  EXPECT_EQ(DeviceSelection::parse("software")->mode, Mode::Software);
  EXPECT_EQ(DeviceSelection::parse("llvmpipe")->mode, Mode::Software);
  auto two = DeviceSelection::parse("2");
  ASSERT_TRUE(two);
  EXPECT_EQ(two->mode, Mode::Index);
  EXPECT_EQ(two->index, 2);
  EXPECT_EQ(two->toString(), "2");
}

TEST(DeviceSelectionTest, RejectsGarbageNamingIt) {
  for (const char* bad : {"-1", "1x", "nvidia", "0.5"}) {
    auto r = DeviceSelection::parse(bad);
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error().message.find(std::string("'") + bad + "'"), std::string::npos);
  }
}

TEST(DeviceSelectionTest, EnvironmentOverridesTheDefault) {
  setenv("WARPVIS_EGL_DEVICE", "software", 1);
  setenv("WARPVIS_GL_DEBUG", "1", 1);
  auto o = applyEnvironment({});
  unsetenv("WARPVIS_EGL_DEVICE");
  unsetenv("WARPVIS_GL_DEBUG");
  ASSERT_TRUE(o);
  EXPECT_EQ(o->device.mode, DeviceSelection::Mode::Software);
  EXPECT_TRUE(o->debug);

  setenv("WARPVIS_EGL_DEVICE", "quantum", 1);
  auto bad = applyEnvironment({});
  unsetenv("WARPVIS_EGL_DEVICE");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("WARPVIS_EGL_DEVICE: EGL device 'quantum'"), std::string::npos);
}

}  // namespace
}  // namespace warpvis::egl
