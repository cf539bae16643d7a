#include <warpvis/encode/Encode.h>
#include <warpvis/image/Compare.h>
#include <warpvis/image/Png.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

namespace warpvis::encode {
namespace {

// A smooth diagonal gradient in all three channels, with a varying alpha (which JPEG drops).
image::Image gradient(int w, int h) {
  image::Image img = image::Image::blank(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = image::toUnorm8(static_cast<double>(x) / std::max(1, w - 1));
      p[1] = image::toUnorm8(static_cast<double>(y) / std::max(1, h - 1));
      p[2] = image::toUnorm8(0.5 + 0.5 * std::sin(0.02 * (x + y)));
      p[3] = static_cast<std::uint8_t>((x * 7 + y) & 0xff);
    }
  }
  return img;
}

// What a volume frame looks like: a black background, a soft coloured blob, and the sharp rim
// where a grid's boundary cuts the volume, plus fine streaks inside it.
image::Image renderedLooking(int w, int h) {
  image::Image img = image::Image::blank(w, h);
  const double cx = 0.5 * w, cy = 0.55 * h, r = 0.35 * std::min(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      const double dx = (x - cx) / r, dy = (y - cy) / r, d = std::sqrt(dx * dx + dy * dy);
      p[3] = 255;
      if (d > 1.0 || x > 0.8 * w) continue;  // outside the grid: background; a straight cut at the right
      const double v = 0.5 + 0.5 * std::cos(6.0 * d + 0.3 * dx);
      const double streak = (x / 3 + y / 7) % 5 == 0 ? 0.15 : 0.0;
      p[0] = image::toUnorm8(0.9 * v + streak);
      p[1] = image::toUnorm8(0.4 + 0.5 * (1.0 - d) * v);
      p[2] = image::toUnorm8(1.0 - 0.8 * v);
    }
  }
  return img;
}

Encoded mustEncode(const image::Image& img, EncodeOptions o) {
  auto e = encode(img, o);
  EXPECT_TRUE(e) << (e ? "" : e.error().message);
  return e ? std::move(*e) : Encoded{};
}

image::Image mustDecode(const Encoded& e) {
  auto d = decodeJpeg(e.bytes);
  EXPECT_TRUE(d) << (d ? "" : d.error().message);
  return d ? std::move(*d) : image::Image{};
}

double psnr(const image::Image& a, const image::Image& b) {
  auto c = image::compareImages(a, b);
  EXPECT_TRUE(c) << (c ? "" : c.error().message);
  return c ? c->psnr : 0.0;
}

TEST(Encode, ParseSubsampling) {
  EXPECT_EQ(*parseSubsampling("444"), Subsampling::S444);
  EXPECT_EQ(*parseSubsampling("422"), Subsampling::S422);
  EXPECT_EQ(*parseSubsampling("420"), Subsampling::S420);
  EXPECT_EQ(*parseSubsampling("gray"), Subsampling::Gray);
  auto bad = parseSubsampling("411");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(bad.error().message.find("411"), std::string::npos);
  EXPECT_FALSE(parseSubsampling(""));
}

TEST(Encode, ValidateRefusesQualityOutOfRange) {
  EXPECT_TRUE(validate({}));
  for (int q : {0, -5, 101, 1000}) {
    EncodeOptions o;
    o.quality = q;
    auto v = validate(o);
    ASSERT_FALSE(v) << q;
    EXPECT_EQ(v.error().code, ErrorCode::InvalidArgument);
    EXPECT_NE(v.error().message.find("quality"), std::string::npos) << v.error().message;
    EXPECT_NE(v.error().message.find("1..100"), std::string::npos) << v.error().message;
    auto e = encode(gradient(8, 8), o);
    ASSERT_FALSE(e);
    EXPECT_NE(e.error().message.find("quality"), std::string::npos);
  }
  for (int q : {1, 100}) {
    EncodeOptions o;
    o.quality = q;
    EXPECT_TRUE(validate(o)) << q;
  }
}

TEST(Encode, RefusesMalformedImages) {
  image::Image empty;
  EXPECT_EQ(encode(empty, {}).error().code, ErrorCode::InvalidArgument);
  image::Image shortBuffer = image::Image::blank(4, 4);
  shortBuffer.rgba.resize(10);
  auto e = encode(shortBuffer, {});
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("64"), std::string::npos) << e.error().message;
}

// PSNR and size both rise with quality, on smooth and on rendered-looking content.
TEST(Encode, QualityOrdersErrorAndSize) {
  for (const image::Image& img : {gradient(640, 480), renderedLooking(640, 480)}) {
    double lastPsnr = 0.0;
    std::size_t lastBytes = 0;
    for (auto [q, floor] : {std::pair{50, 30.0}, std::pair{80, 33.0}, std::pair{95, 38.0}}) {
      EncodeOptions o;
      o.quality = q;
      const Encoded e = mustEncode(img, o);
      EXPECT_EQ(e.format, ImageEncoding::Jpeg);
      EXPECT_EQ(e.width, 640);
      EXPECT_EQ(e.height, 480);
      EXPECT_GE(e.seconds, 0.0);
      ASSERT_GE(e.bytes.size(), 4u);
      EXPECT_EQ(e.bytes[0], 0xff);  // SOI marker
      EXPECT_EQ(e.bytes[1], 0xd8);
      const double p = psnr(img, mustDecode(e));
      EXPECT_GT(p, floor) << "q" << q;
      EXPECT_GT(p, lastPsnr) << "q" << q;
      EXPECT_GT(e.bytes.size(), lastBytes) << "q" << q;
      lastPsnr = p;
      lastBytes = e.bytes.size();
    }
  }
}

TEST(Encode, DecodedJpegIsOpaque) {
  const image::Image img = gradient(33, 17);
  const image::Image d = mustDecode(mustEncode(img, {}));
  ASSERT_EQ(d.rgba.size(), img.rgba.size());
  for (std::size_t i = 3; i < d.rgba.size(); i += 4) ASSERT_EQ(d.rgba[i], 255);
}

TEST(Encode, GrayGivesEqualChannels) {
  EncodeOptions o;
  o.subsampling = Subsampling::Gray;
  const image::Image d = mustDecode(mustEncode(renderedLooking(200, 150), o));
  ASSERT_EQ(d.width, 200);
  for (int y = 0; y < d.height; ++y) {
    for (int x = 0; x < d.width; ++x) {
      const std::uint8_t* p = d.pixel(x, y);
      ASSERT_EQ(p[0], p[1]) << x << "," << y;
      ASSERT_EQ(p[1], p[2]) << x << "," << y;
    }
  }
}

// A 1-pixel red/blue checker: 4:4:4 keeps each pixel's hue, 4:2:0 averages the chroma of every
// 2x2 block (red and blue become purple), which a channel error far above 4:4:4's shows.
TEST(Encode, Chroma420LosesWhat444Keeps) {
  image::Image img = image::Image::blank(64, 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      const bool red = (x + y) % 2 == 0;
      p[0] = red ? 255 : 0;
      p[2] = red ? 0 : 255;
      p[3] = 255;
    }
  }
  EncodeOptions o;
  o.quality = 95;
  o.subsampling = Subsampling::S444;
  const auto full = image::compareImages(img, mustDecode(mustEncode(img, o)));
  o.subsampling = Subsampling::S420;
  const auto half = image::compareImages(img, mustDecode(mustEncode(img, o)));
  ASSERT_TRUE(full && half);
  EXPECT_LT(full->meanAbsError, 10.0);
  EXPECT_GT(half->meanAbsError, 40.0);
  EXPECT_GT(half->meanAbsError, 4.0 * full->meanAbsError);
}

TEST(Encode, PngRoundTripIsExact) {
  const image::Image img = gradient(301, 17);  // alpha varies: PNG keeps it
  EncodeOptions o;
  o.format = ImageEncoding::Png;
  o.quality = 3;  // ignored for PNG
  const Encoded e = mustEncode(img, o);
  EXPECT_EQ(e.format, ImageEncoding::Png);
  auto d = image::decodePng(e.bytes, "encoded");
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->width, img.width);
  EXPECT_EQ(d->height, img.height);
  EXPECT_EQ(d->rgba, img.rgba);
}

TEST(Encode, OddSizes) {
  for (auto [w, h] : {std::pair{1, 1}, std::pair{3, 1}, std::pair{1, 3}, std::pair{301, 17}}) {
    image::Image img = image::Image::blank(w, h);
    for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
      img.rgba[i] = 200;
      img.rgba[i + 1] = 100;
      img.rgba[i + 2] = 50;
      img.rgba[i + 3] = 255;
    }
    for (Subsampling s : {Subsampling::S444, Subsampling::S422, Subsampling::S420, Subsampling::Gray}) {
      EncodeOptions o;
      o.quality = 90;
      o.subsampling = s;
      const image::Image d = mustDecode(mustEncode(img, o));
      ASSERT_EQ(d.width, w);
      ASSERT_EQ(d.height, h);
      if (s != Subsampling::Gray) {
        const auto c = image::compareImages(img, d);
        ASSERT_TRUE(c);
        EXPECT_LE(c->maxError, 4) << w << "x" << h << " " << toString(s);
      }
    }
  }
}

TEST(Encode, DecodeRefusesGarbageAndTruncation) {
  EXPECT_EQ(decodeJpeg({}).error().code, ErrorCode::BadData);
  const std::vector<std::uint8_t> text = {'h', 'e', 'l', 'l', 'o'};
  auto t = decodeJpeg(text);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error().code, ErrorCode::BadData);
  EXPECT_NE(t.error().message.find("JPEG"), std::string::npos);

  std::mt19937 rng(7);
  std::vector<std::uint8_t> noise(4096);
  for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
  EXPECT_FALSE(decodeJpeg(noise));
  noise[0] = 0xff, noise[1] = 0xd8;  // a JPEG start followed by noise
  EXPECT_FALSE(decodeJpeg(noise));

  const Encoded e = mustEncode(renderedLooking(160, 120), {});
  for (std::size_t cut : {std::size_t{2}, std::size_t{20}, std::size_t{200}, e.bytes.size() / 2, e.bytes.size() - 2}) {
    auto d = decodeJpeg(std::span(e.bytes.data(), cut));
    EXPECT_FALSE(d) << "cut at " << cut;
    if (!d) {
      EXPECT_EQ(d.error().code, ErrorCode::BadData) << d.error().message;
    }
  }
  // Flipped bytes in the entropy-coded data: an error or some image, never a crash.
  std::vector<std::uint8_t> corrupt = e.bytes;
  for (std::size_t i = corrupt.size() / 2; i < corrupt.size() - 2; i += 97) corrupt[i] ^= 0x5a;
  (void)decodeJpeg(corrupt);
}

// A header claiming 65500x65500 is refused before 16 GiB is allocated.
TEST(Encode, DecodeRefusesHugeHeader) {
  std::vector<std::uint8_t> bytes = mustEncode(gradient(16, 16), {}).bytes;
  bool patched = false;
  for (std::size_t i = 2; i + 8 < bytes.size(); ++i) {
    if (bytes[i] == 0xff && bytes[i + 1] == 0xc0) {  // SOF0: length(2) precision(1) height(2) width(2)
      bytes[i + 5] = 0xff, bytes[i + 6] = 0xdc;
      bytes[i + 7] = 0xff, bytes[i + 8] = 0xdc;
      patched = true;
      break;
    }
  }
  ASSERT_TRUE(patched);
  auto d = decodeJpeg(bytes);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, ErrorCode::LimitExceeded) << d.error().message;
}

}  // namespace
}  // namespace warpvis::encode
