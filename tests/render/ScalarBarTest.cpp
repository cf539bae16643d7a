// The scalar bar burned into frames (render/ScalarBar.h): round ticks as the browser's
// scalarbar.js picks them, labels as it writes them, the colours of the transfer function along
// the bar, text drawn, the frame outside the box untouched, and clear errors for a frame too
// small or a font that cannot be read.

#include <warpvis/render/ScalarBar.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

namespace warpvis::render {
namespace {

image::Image grey(int w, int h) {
  image::Image im = image::Image::blank(w, h);
  for (std::size_t i = 0; i < im.rgba.size(); ++i) im.rgba[i] = (i % 4 == 3) ? 255 : 60;
  return im;
}

TEST(ScalarBarTest, TicksAreRoundValuesInsideTheRange) {
  EXPECT_EQ(scalarBarTicks(0.1, 0.9, Mapping::Linear), (std::vector<double>{0.2, 0.4, 0.6, 0.8}));
  EXPECT_EQ(scalarBarTicks(0.0, 1.0, Mapping::Linear), (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_EQ(scalarBarTicks(-3.0, 7.0, Mapping::Linear), (std::vector<double>{-2.0, 0.0, 2.0, 4.0, 6.0}));
  EXPECT_EQ(scalarBarTicks(1.0, 1000.0, Mapping::Log), (std::vector<double>{1.0, 10.0, 100.0, 1000.0}));
  EXPECT_EQ(scalarBarTicks(1.0, 50.0, Mapping::Log), (std::vector<double>{1.0, 2.0, 5.0, 10.0, 20.0, 50.0}));
  EXPECT_TRUE(scalarBarTicks(1.0, 1.0, Mapping::Linear).empty());
}

TEST(ScalarBarTest, LabelsAreWrittenAsTheBrowserWritesThem) {
  EXPECT_EQ(formatTickValue(0.0), "0");
  EXPECT_EQ(formatTickValue(0.25), "0.25");
  EXPECT_EQ(formatTickValue(12.345678), "12.346");
  EXPECT_EQ(formatTickValue(-4.0), "-4");
  EXPECT_EQ(formatTickValue(123456.0), "1.235e+5");
  EXPECT_EQ(formatTickValue(0.0001234), "1.234e-4");
}

TEST(ScalarBarTest, TheBarHasTheTransferColoursTextAndLeavesTheFrameElse) {
  const TransferFunction tf = *preset("hue", 0.0, 1.0, 0.8);
  image::Image im = grey(640, 480);
  const image::Image before = im;
  auto bar = drawScalarBar(im, tf, "density");
  ASSERT_TRUE(bar) << bar.error().message;
  const ScalarBarLayout& l = *bar;
  EXPECT_GT(l.boxX, 640 / 2);
  EXPECT_LT(l.barTop, l.barBottom);
  // The ramp: blue at the bottom (lo), green half way, red at the top (hi) — hue's exact colours.
  const int x = l.barX + l.barWidth / 2;
  const auto rgb = [&](int y) {
    const std::uint8_t* p = im.pixel(x, y);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(rgb(l.barBottom), (std::array<int, 3>{0, 0, 255}));
  EXPECT_EQ(rgb(l.barTop), (std::array<int, 3>{255, 0, 0}));
  const int mid = (l.barTop + l.barBottom) / 2;
  const glm::dvec4 want = evaluate(tf, double(l.barBottom - mid) / double(l.barBottom - l.barTop));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(rgb(mid)[c], image::toUnorm8(want[c])) << c;
  // Ticks: the ends and round values, labelled, lower values lower on the bar.
  ASSERT_GE(l.ticks.size(), 3u);
  EXPECT_EQ(l.ticks.front().value, 0.0);
  EXPECT_EQ(l.ticks.front().label, "0");
  EXPECT_EQ(l.ticks.back().value, 1.0);
  for (std::size_t k = 1; k < l.ticks.size(); ++k) EXPECT_LT(l.ticks[k].y, l.ticks[k - 1].y);
  // Text: white-ish glyph pixels left of the bar, inside the box (the box darkens to 33).
  int text = 0;
  for (int y = l.boxY; y < l.boxY + l.boxHeight; ++y)
    for (int px = l.boxX; px < l.barX - 2; ++px) text += im.pixel(px, y)[0] > 150;
  EXPECT_GT(text, 100);
  // Outside the box nothing changed.
  int changed = 0;
  for (int y = 0; y < im.height; ++y)
    for (int px = 0; px < im.width; ++px) {
      const bool inBox = px >= l.boxX && px < l.boxX + l.boxWidth && y >= l.boxY && y < l.boxY + l.boxHeight;
      if (!inBox) changed += std::memcmp(im.pixel(px, y), before.pixel(px, y), 4) != 0;
    }
  EXPECT_EQ(changed, 0);
}

TEST(ScalarBarTest, ATooSmallFrameOrAnUnreadableFontIsAClearError) {
  const TransferFunction tf = *preset("grey", 0.0, 1.0);
  image::Image tiny = grey(40, 30);
  const image::Image before = tiny;
  auto small = drawScalarBar(tiny, tf, "f");
  ASSERT_FALSE(small);
  EXPECT_NE(small.error().message.find("too small"), std::string::npos) << small.error().message;
  EXPECT_EQ(tiny.rgba, before.rgba);
  // A thread of its own: each thread loads its face once, from $WARPVIS_FONT when set.
  const std::string notAFont = ::testing::TempDir() + "/not-a-font.ttf";
  std::ofstream(notAFont) << "no glyphs here";
  ::setenv("WARPVIS_FONT", notAFont.c_str(), 1);
  std::string message;
  std::thread([&] {
    image::Image im = grey(320, 240);
    auto r = drawScalarBar(im, tf, "f");
    message = r ? "drawn" : r.error().message;
  }).join();
  ::unsetenv("WARPVIS_FONT");
  EXPECT_NE(message.find("is not a TrueType font"), std::string::npos) << message;
  EXPECT_NE(message.find(notAFont), std::string::npos) << message;
}

}  // namespace
}  // namespace warpvis::render
