#pragma once
// PNG files of Image (8-bit RGBA, row 0 at the top). Reading accepts every PNG colour type and
// bit depth and converts to RGBA8; sample values are taken as stored (gAMA, sRGB and iCCP
// chunks are not applied), because a comparison wants the bytes a renderer wrote, not a
// colour-managed view of them.

#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace warpvis::image {

// Largest image read or written: a malformed or hostile header must not make us allocate
// gigabytes. 2^28 pixels is 1 GiB of RGBA8.
inline constexpr int kMaxPngSide = 65536;
inline constexpr std::int64_t kMaxPngPixels = std::int64_t{1} << 28;

// Encodes `image` as an RGBA8 PNG in memory (e.g. for an HTTP response).
Result<std::vector<std::uint8_t>> encodePng(const Image& image);

// Writes `image` as an RGBA8 PNG. The file appears complete or not at all: the data goes to a
// temporary file beside `path`, which is then renamed over it.
Result<void> writePng(const std::filesystem::path& path, const Image& image);

// Decodes PNG bytes; `name` (a file name, "upload", …) starts every error message.
Result<Image> decodePng(std::span<const std::uint8_t> bytes, const std::string& name);

// Reads a PNG file. NotFound when it cannot be opened; BadData when it is not a PNG, is
// truncated or corrupt; LimitExceeded beyond kMaxPngSide / kMaxPngPixels.
Result<Image> readPng(const std::filesystem::path& path);

}  // namespace warpvis::image
