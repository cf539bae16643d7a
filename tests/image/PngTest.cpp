// PNG files: bit-exact round trips, row order checked against libpng's own simplified reader,
// every colour type and bit depth (written here with libpng directly) converted to RGBA8 as
// expected, and missing, truncated, corrupt and oversized files refused by name.

#include <warpvis/image/Png.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <png.h>
#include <random>
#include <zlib.h>

namespace warpvis::image {
namespace {

namespace fs = std::filesystem;

Image randomImage(int width, int height, std::uint32_t seed) {
  Image image = Image::blank(width, height);
  std::mt19937 rng(seed);
  for (auto& byte : image.rgba) byte = static_cast<std::uint8_t>(rng() & 0xFF);
  return image;
}

std::vector<std::uint8_t> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// --- PNG files written with libpng directly, in formats writePng never produces --------------------

struct RawPng {
  int width = 0, height = 0;
  int bitDepth = 8;
  int colorType = PNG_COLOR_TYPE_RGB;
  int interlace = PNG_INTERLACE_NONE;
  std::vector<std::uint8_t> rows;  // packed rows as PNG stores them (16-bit samples big-endian)
  std::vector<png_color> palette = {};
  std::vector<png_byte> trnsAlpha = {};  // palette images: alpha per palette entry
  bool trnsColor = false;                // grey/RGB images: one colour made transparent
  png_color_16 trns{};
};

// Only trivially destructible locals here: libpng's longjmp on error returns into this frame.
bool writeRawPngTo(std::FILE* file, const RawPng& p, png_bytepp rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(p.width), static_cast<png_uint_32>(p.height), p.bitDepth,
               p.colorType, p.interlace, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!p.palette.empty()) png_set_PLTE(png, info, p.palette.data(), static_cast<int>(p.palette.size()));
  if (!p.trnsAlpha.empty()) png_set_tRNS(png, info, p.trnsAlpha.data(), static_cast<int>(p.trnsAlpha.size()), nullptr);
  if (p.trnsColor) png_set_tRNS(png, info, nullptr, 0, &p.trns);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

void writeRawPng(const fs::path& path, RawPng p) {
  const std::size_t rowBytes = p.rows.size() / static_cast<std::size_t>(p.height);
  std::vector<png_bytep> rows(static_cast<std::size_t>(p.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = p.rows.data() + y * rowBytes;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  const bool ok = writeRawPngTo(file, p, rows.data());
  std::fclose(file);
  ASSERT_TRUE(ok);
}

// Decodes with libpng's simplified API: a reader independent of ours, to check row order.
std::vector<std::uint8_t> decodeWithLibpng(const fs::path& path, int& width, int& height) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&image, path.c_str()) == 0) return {};
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> out(PNG_IMAGE_SIZE(image));
  // A positive row stride: the first row in memory is the first (top) row of the file.
  if (png_image_finish_read(&image, nullptr, out.data(), 0, nullptr) == 0) return {};
  width = static_cast<int>(image.width);
  height = static_cast<int>(image.height);
  return out;
}

// A PNG chunk with its length and CRC, for files crafted byte by byte.
void appendChunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
  const auto be32 = [&out](std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
  };
  be32(static_cast<std::uint32_t>(data.size()));
  const std::size_t typeAt = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  be32(static_cast<std::uint32_t>(crc32(0, out.data() + typeAt, static_cast<uInt>(data.size() + 4))));
}

std::vector<std::uint8_t> headerOnlyPng(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  for (std::uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) ihdr.push_back(static_cast<std::uint8_t>(v >> shift));
  ihdr.insert(ihdr.end(), {8, PNG_COLOR_TYPE_GRAY, 0, 0, 0});
  appendChunk(out, "IHDR", ihdr);
  appendChunk(out, "IDAT", {});  // png_read_info stops at the first IDAT: the size check comes next
  appendChunk(out, "IEND", {});
  return out;
}

// --- Round trips ----------------------------------------------------------------------------------

TEST(PngTest, RoundTripIsBitExactForRandomImagesOfOddSizes) {
  test::TempDir dir;
  std::uint32_t seed = 1;
  for (auto [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {3, 7}, {7, 3}, {64, 33}, {257, 5}}) {
    const Image image = randomImage(w, h, seed++);
    const fs::path path = dir.path() / ("r" + std::to_string(w) + "x" + std::to_string(h) + ".png");
    ASSERT_TRUE(writePng(path, image));
    auto back = readPng(path);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->width, w);
    EXPECT_EQ(back->height, h);
    EXPECT_EQ(back->rgba, image.rgba) << w << "x" << h;

    // The in-memory encoding is the file's content, and decodes the same.
    auto encoded = encodePng(image);
    ASSERT_TRUE(encoded) << encoded.error().message;
    EXPECT_EQ(*encoded, readBytes(path));
    auto decoded = decodePng(*encoded, "memory");
    ASSERT_TRUE(decoded) << decoded.error().message;
    EXPECT_EQ(decoded->rgba, image.rgba);
  }
}

TEST(PngTest, RowZeroIsTheTopRowOfTheFile) {
  test::TempDir dir;
  // 2x3, each row a distinct colour, columns distinct too, alpha varying.
  Image image = Image::blank(2, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 2; ++x) {
      std::uint8_t* p = image.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(10 + 100 * y);
      p[1] = static_cast<std::uint8_t>(20 + 50 * x);
      p[2] = static_cast<std::uint8_t>(y * 2 + x);
      p[3] = static_cast<std::uint8_t>(255 - 40 * y);
    }
  }
  ASSERT_TRUE(writePng(dir.path() / "rows.png", image));
  int width = 0, height = 0;
  const std::vector<std::uint8_t> raw = decodeWithLibpng(dir.path() / "rows.png", width, height);
  ASSERT_EQ(width, 2);
  ASSERT_EQ(height, 3);
  // First row of the file: red 10; last: red 210.
  EXPECT_EQ(raw[0], 10);
  EXPECT_EQ(raw[4 * 2 * 2], 210);
  EXPECT_EQ(raw, image.rgba);

  // And our reader puts a file's first row at y = 0: a grey gradient 0, 100, 200 from the top.
  writeRawPng(dir.path() / "grey.png", {1, 3, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, {0, 100, 200}});
  auto grey = readPng(dir.path() / "grey.png");
  ASSERT_TRUE(grey) << grey.error().message;
  EXPECT_EQ(grey->pixel(0, 0)[0], 0);
  EXPECT_EQ(grey->pixel(0, 2)[0], 200);
}

TEST(PngTest, WriteReplacesAtomicallyAndLeavesNoTemporary) {
  test::TempDir dir;
  const fs::path path = dir.path() / "out.png";
  ASSERT_TRUE(writePng(path, randomImage(5, 5, 7)));
  const Image second = randomImage(9, 2, 8);
  ASSERT_TRUE(writePng(path, second));
  auto back = readPng(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->rgba, second.rgba);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
}

TEST(PngTest, WriteRefusesBadImagesAndFolders) {
  test::TempDir dir;
  Image empty;
  auto r = writePng(dir.path() / "empty.png", empty);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::InvalidArgument);
  EXPECT_NE(r.error().message.find("empty.png"), std::string::npos) << r.error().message;

  Image shortData = Image::blank(4, 4);
  shortData.rgba.pop_back();
  EXPECT_FALSE(encodePng(shortData));
  EXPECT_FALSE(encodePng(Image{70000, 1, std::vector<std::uint8_t>(70000 * 4)}));

  r = writePng(dir.path() / "no" / "such" / "folder.png", randomImage(2, 2, 1));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("folder.png"), std::string::npos) << r.error().message;
  EXPECT_FALSE(fs::exists(dir.path() / "no"));
}

// --- Every PNG format converts to RGBA8 ------------------------------------------------------------

TEST(PngTest, ReadsGrey8AsOpaqueRgb) {
  test::TempDir dir;
  writeRawPng(dir.path() / "g.png", {3, 1, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, {0, 77, 255}});
  auto image = readPng(dir.path() / "g.png");
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image->rgba, (std::vector<std::uint8_t>{0, 0, 0, 255, 77, 77, 77, 255, 255, 255, 255, 255}));
}

TEST(PngTest, ReadsGreyAlpha8AndGrey1) {
  test::TempDir dir;
  writeRawPng(dir.path() / "ga.png", {2, 1, 8, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_INTERLACE_NONE, {30, 40, 50, 60}});
  auto ga = readPng(dir.path() / "ga.png");
  ASSERT_TRUE(ga) << ga.error().message;
  EXPECT_EQ(ga->rgba, (std::vector<std::uint8_t>{30, 30, 30, 40, 50, 50, 50, 60}));

  // 1-bit grey, 3 pixels packed high bit first: 1, 0, 1 → 255, 0, 255.
  writeRawPng(dir.path() / "g1.png", {3, 1, 1, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, {0b1010'0000}});
  auto g1 = readPng(dir.path() / "g1.png");
  ASSERT_TRUE(g1) << g1.error().message;
  EXPECT_EQ(g1->rgba, (std::vector<std::uint8_t>{255, 255, 255, 255, 0, 0, 0, 255, 255, 255, 255, 255}));
}

TEST(PngTest, Reads16BitRgbRoundingTo8Bits) {
  test::TempDir dir;
  // Samples big-endian, 8-bit value = round(v · 255 / 65535). v·257 is exactly v in 8 bits; 0x00FF
  // is 0.99 → 1 (truncating to the high byte would give 0); 0xFE7F is 253.51 → 254.
  const std::array<std::uint16_t, 6> samples = {0x0000, 0x8080, 0xFFFF, 0x00FF, 0xFE7F, 0x1234};
  RawPng p{2, 1, 16, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, {}};
  for (std::uint16_t v : samples) {
    p.rows.push_back(static_cast<std::uint8_t>(v >> 8));
    p.rows.push_back(static_cast<std::uint8_t>(v & 0xFF));
  }
  writeRawPng(dir.path() / "rgb16.png", p);
  auto image = readPng(dir.path() / "rgb16.png");
  ASSERT_TRUE(image) << image.error().message;
  // 0x1234 = 4660 → 4660 · 255 / 65535 = 18.13 → 18.
  EXPECT_EQ(image->rgba, (std::vector<std::uint8_t>{0, 128, 255, 255, 1, 254, 18, 255}));
}

TEST(PngTest, Reads16BitRgbaAndTransparentColour) {
  test::TempDir dir;
  RawPng p{1, 1, 16, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, {0x0A, 0x0A, 0x14, 0x14, 0x1E, 0x1E, 0x80, 0x80}};
  writeRawPng(dir.path() / "rgba16.png", p);
  auto rgba16 = readPng(dir.path() / "rgba16.png");
  ASSERT_TRUE(rgba16) << rgba16.error().message;
  EXPECT_EQ(rgba16->rgba, (std::vector<std::uint8_t>{10, 20, 30, 128}));

  // RGB with a tRNS colour: that colour becomes alpha 0, others 255.
  RawPng t{2, 1, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, {1, 2, 3, 4, 5, 6}};
  t.trnsColor = true;
  t.trns.red = 4;
  t.trns.green = 5;
  t.trns.blue = 6;
  writeRawPng(dir.path() / "trns.png", t);
  auto trns = readPng(dir.path() / "trns.png");
  ASSERT_TRUE(trns) << trns.error().message;
  EXPECT_EQ(trns->rgba, (std::vector<std::uint8_t>{1, 2, 3, 255, 4, 5, 6, 0}));
}

TEST(PngTest, ReadsPaletteWithTransparency) {
  test::TempDir dir;
  // 4-bit indices 0, 1, 2 (packed), three palette entries, the second half transparent.
  RawPng p{3, 1, 4, PNG_COLOR_TYPE_PALETTE, PNG_INTERLACE_NONE, {0x01, 0x20}};
  p.palette = {{200, 0, 0}, {0, 150, 0}, {0, 0, 100}};
  p.trnsAlpha = {255, 128};  // entry 2 has no tRNS value: opaque
  writeRawPng(dir.path() / "pal.png", p);
  auto image = readPng(dir.path() / "pal.png");
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image->rgba, (std::vector<std::uint8_t>{200, 0, 0, 255, 0, 150, 0, 128, 0, 0, 100, 255}));
}

TEST(PngTest, ReadsInterlacedImages) {
  test::TempDir dir;
  const Image source = randomImage(13, 11, 42);
  RawPng p{13, 11, 8, PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_ADAM7, source.rgba};
  writeRawPng(dir.path() / "adam7.png", p);
  auto image = readPng(dir.path() / "adam7.png");
  ASSERT_TRUE(image) << image.error().message;
  EXPECT_EQ(image->rgba, source.rgba);
}

// --- Bad files ----------------------------------------------------------------------------------

void expectError(const Result<Image>& r, ErrorCode code, const std::string& name, const std::string& what) {
  ASSERT_FALSE(r) << name;
  EXPECT_EQ(r.error().code, code) << r.error().message;
  EXPECT_NE(r.error().message.find(name), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
}

TEST(PngTest, MissingFileAndFolderAreRefusedByName) {
  test::TempDir dir;
  const fs::path missing = dir.path() / "missing.png";
  expectError(readPng(missing), ErrorCode::NotFound, missing.string(), "no such file");
  expectError(readPng(dir.path()), ErrorCode::BadData, dir.path().string(), "folder");
}

TEST(PngTest, GarbageAndEmptyFilesAreNotPng) {
  test::TempDir dir;
  writeBytes(dir.path() / "empty.png", {});
  expectError(readPng(dir.path() / "empty.png"), ErrorCode::BadData, "empty.png", "not a PNG file");
  std::vector<std::uint8_t> garbage(1000);
  std::mt19937 rng(3);
  for (auto& b : garbage) b = static_cast<std::uint8_t>(rng() & 0xFF);
  writeBytes(dir.path() / "garbage.png", garbage);
  expectError(readPng(dir.path() / "garbage.png"), ErrorCode::BadData, "garbage.png", "not a PNG file");
  // A PNG signature followed by garbage gets past the signature check into libpng.
  std::copy_n(headerOnlyPng(1, 1).begin(), 8, garbage.begin());
  writeBytes(dir.path() / "signed.png", garbage);
  expectError(readPng(dir.path() / "signed.png"), ErrorCode::BadData, "signed.png", "bad PNG");
}

TEST(PngTest, TruncatedFilesAreRefusedAtEveryLength) {
  test::TempDir dir;
  auto encoded = encodePng(randomImage(40, 30, 9));
  ASSERT_TRUE(encoded);
  const std::vector<std::uint8_t>& full = *encoded;
  for (std::size_t length : {std::size_t{4}, std::size_t{8}, std::size_t{20}, std::size_t{33}, std::size_t{60},
                             full.size() / 2, full.size() - 13, full.size() - 4, full.size() - 1}) {
    SCOPED_TRACE(length);
    const std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(length));
    writeBytes(dir.path() / "cut.png", cut);
    auto r = readPng(dir.path() / "cut.png");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::BadData) << r.error().message;
    EXPECT_NE(r.error().message.find("cut.png"), std::string::npos) << r.error().message;
  }
  // Cut inside the image data, the message says what happened.
  const std::vector<std::uint8_t> half(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(full.size() / 2));
  expectError(decodePng(half, "half.png"), ErrorCode::BadData, "half.png", "truncated");
}

TEST(PngTest, CorruptImageDataIsRefused) {
  test::TempDir dir;
  auto encoded = encodePng(randomImage(40, 30, 10));
  ASSERT_TRUE(encoded);
  for (std::size_t at : {encoded->size() / 3, encoded->size() / 2, encoded->size() - 20}) {
    std::vector<std::uint8_t> bytes = *encoded;
    bytes[at] = static_cast<std::uint8_t>(bytes[at] ^ 0x5A);
    expectError(decodePng(bytes, "flipped.png"), ErrorCode::BadData, "flipped.png", "bad PNG");
  }
}

TEST(PngTest, OversizedHeadersAreRefusedBeforeAllocating) {
  expectError(decodePng(headerOnlyPng(70000, 1), "wide.png"), ErrorCode::LimitExceeded, "wide.png", "70000x1");
  // 20000² = 4·10^8 > 2^28 pixels, each side within 65536: would be 1.6 GB.
  expectError(decodePng(headerOnlyPng(20000, 20000), "big.png"), ErrorCode::LimitExceeded, "big.png", "20000x20000");
  // A legal size with no image data is truncated, not a crash.
  expectError(decodePng(headerOnlyPng(16, 16), "nodata.png"), ErrorCode::BadData, "nodata.png", "bad PNG");
}

}  // namespace
}  // namespace warpvis::image
