// PNG encoding and decoding with libpng.
//
// libpng reports errors by longjmp to a setjmp point. Jumping over a C++ frame skips its
// destructors, so each setjmp lives in a small function (encodeRows, readHeader, readRows)
// whose frame, like the callbacks libpng calls, holds no object with a destructor; everything
// owned (buffers, the libpng structs) lives in the callers, which a jump never crosses. The
// error callback copies libpng's message into a fixed buffer for the same reason.

#include <warpvis/image/Png.h>

#include <algorithm>
#include <atomic>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <new>
#include <png.h>
#include <unistd.h>

namespace warpvis::image {
namespace {

namespace fs = std::filesystem;

struct PngState {
  char message[256] = {};
  // Encoding: where the bytes go.
  std::vector<std::uint8_t>* out = nullptr;
  // Decoding: the bytes read and the read position.
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t pos = 0;
};

[[noreturn]] void onPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

// Warnings (e.g. about an ICC profile we ignore anyway) would go to stderr: a library stays quiet.
void onPngWarning(png_structp, png_const_charp) {}

void writeToVector(png_structp png, png_bytep bytes, std::size_t count) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  bool outOfMemory = false;
  try {
    state->out->insert(state->out->end(), bytes, bytes + count);
  } catch (const std::bad_alloc&) {
    outOfMemory = true;
  }
  // Outside the handler: jumping out of a catch block would leak the exception.
  if (outOfMemory) png_error(png, "out of memory");
}

void flushNothing(png_structp) {}

void readFromMemory(png_structp png, png_bytep bytes, std::size_t count) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  if (count > state->size - state->pos) png_error(png, "unexpected end of data (the file is truncated)");
  std::memcpy(bytes, state->data + state->pos, count);
  state->pos += count;
}

std::string sizeText(std::int64_t width, std::int64_t height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

Result<void> checkImage(const Image& image) {
  if (image.width < 1 || image.height < 1 || image.width > kMaxPngSide || image.height > kMaxPngSide ||
      std::int64_t{image.width} * image.height > kMaxPngPixels) {
    return makeError(ErrorCode::InvalidArgument,
                     "image size " + sizeText(image.width, image.height) + " is not 1..65536 per side, <= 2^28 pixels");
  }
  if (image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4) {
    return makeError(ErrorCode::InvalidArgument, "image " + sizeText(image.width, image.height) + " holds " +
                                                     std::to_string(image.rgba.size()) + " bytes, not width*height*4");
  }
  return {};
}

// The setjmp frames below hold only trivially destructible values (see the file comment).

bool encodeRows(png_structp png, png_infop info, const Image& image) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) png_write_row(png, image.pixel(0, y));
  png_write_end(png, info);
  return true;
}

struct Header {
  png_uint_32 width = 0, height = 0;
  int bitDepth = 0, colorType = 0;
  std::size_t rowBytes = 0;
  int channels = 0, outBitDepth = 0;
};

bool readHeader(png_structp png, png_infop info, Header& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, png_get_error_ptr(png), readFromMemory);
  png_read_info(png, info);
  png_get_IHDR(png, info, &h.width, &h.height, &h.bitDepth, &h.colorType, nullptr, nullptr, nullptr);
  // Palette → RGB, grey below 8 bits → 8 bits, a tRNS chunk → an alpha channel.
  png_set_expand(png);
  // 16 → 8 bits rounding to nearest (png_set_strip_16 would truncate: 0x00FF → 0, not 1).
  if (h.bitDepth == 16) png_set_scale_16(png);
  if ((h.colorType & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  if ((h.colorType & PNG_COLOR_MASK_ALPHA) == 0 && png_get_valid(png, info, PNG_INFO_tRNS) == 0)
    png_set_add_alpha(png, 0xFF, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  h.rowBytes = png_get_rowbytes(png, info);
  h.channels = png_get_channels(png, info);
  h.outBitDepth = png_get_bit_depth(png, info);
  return true;
}

bool readRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  // Reads up to IEND, so a file cut after its image data is still reported as truncated.
  png_read_end(png, info);
  return true;
}

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, &info); }
};

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, &info, nullptr); }
};

}  // namespace

Result<std::vector<std::uint8_t>> encodePng(const Image& image) {
  if (auto ok = checkImage(image); !ok) return ok.error();
  std::vector<std::uint8_t> out;
  PngState state;
  state.out = &out;
  WriteStructs s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, onPngError, onPngWarning);
  if (s.png != nullptr) s.info = png_create_info_struct(s.png);
  if (s.png == nullptr || s.info == nullptr) return makeError(ErrorCode::Internal, "PNG encoder: out of memory");
  png_set_write_fn(s.png, &state, writeToVector, flushNothing);
  if (!encodeRows(s.png, s.info, image)) {
    return makeError(ErrorCode::Internal, std::string("PNG encoder: ") + state.message);
  }
  return out;
}

Result<void> writePng(const fs::path& path, const Image& image) {
  auto bytes = encodePng(image);
  if (!bytes) return makeError(bytes.error().code, path.string() + ": " + bytes.error().message);
  // Unique per process and call, so concurrent writers of one path never share a temporary.
  static std::atomic<std::uint64_t> counter{0};
  const fs::path tmp = path.string() + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return makeError(ErrorCode::NotFound, tmp.string() + ": cannot create");
    out.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      return makeError(ErrorCode::Internal, tmp.string() + ": write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    return makeError(ErrorCode::Internal, path.string() + ": rename failed (" + ec.message() + ")");
  }
  return {};
}

Result<Image> decodePng(std::span<const std::uint8_t> bytes, const std::string& name) {
  constexpr std::size_t kSignature = 8;
  if (bytes.size() < kSignature || png_sig_cmp(bytes.data(), 0, kSignature) != 0) {
    return makeError(ErrorCode::BadData, name + ": not a PNG file" + (bytes.empty() ? " (it is empty)" : ""));
  }
  PngState state;
  state.data = bytes.data();
  state.size = bytes.size();
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, onPngError, onPngWarning);
  if (s.png != nullptr) s.info = png_create_info_struct(s.png);
  if (s.png == nullptr || s.info == nullptr)
    return makeError(ErrorCode::Internal, name + ": PNG decoder: out of memory");

  Header h;
  if (!readHeader(s.png, s.info, h)) return makeError(ErrorCode::BadData, name + ": bad PNG: " + state.message);
  if (h.width > static_cast<png_uint_32>(kMaxPngSide) || h.height > static_cast<png_uint_32>(kMaxPngSide) ||
      std::int64_t{h.width} * std::int64_t{h.height} > kMaxPngPixels) {
    return makeError(ErrorCode::LimitExceeded, name + ": PNG image " + sizeText(h.width, h.height) +
                                                   " is larger than 65536 per side or 2^28 pixels");
  }
  if (h.channels != 4 || h.outBitDepth != 8 || h.rowBytes != std::size_t{h.width} * 4) {
    return makeError(ErrorCode::Internal, name + ": PNG colour type " + std::to_string(h.colorType) + ", " +
                                              std::to_string(h.bitDepth) + " bits did not convert to RGBA8");
  }

  Image image;
  std::vector<png_bytep> rows;
  try {
    image = Image::blank(static_cast<int>(h.width), static_cast<int>(h.height));
    rows.resize(h.height);
  } catch (const std::bad_alloc&) {
    return makeError(ErrorCode::LimitExceeded,
                     name + ": out of memory for a " + sizeText(h.width, h.height) + " image");
  }
  for (int y = 0; y < image.height; ++y) rows[static_cast<std::size_t>(y)] = image.pixel(0, y);
  if (!readRows(s.png, s.info, rows.data())) return makeError(ErrorCode::BadData, name + ": bad PNG: " + state.message);
  return image;
}

Result<Image> readPng(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return makeError(ErrorCode::BadData, path.string() + ": is a folder, not a PNG file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    const bool exists = fs::exists(path, ec);
    return makeError(ErrorCode::NotFound,
                     path.string() + (exists ? ": cannot open" : ": cannot open (no such file or directory)"));
  }
  const std::streamoff size = in.tellg();
  if (size < 0) return makeError(ErrorCode::BadData, path.string() + ": cannot tell its size");
  std::vector<std::uint8_t> bytes;
  try {
    bytes.resize(static_cast<std::size_t>(size));
  } catch (const std::bad_alloc&) {
    return makeError(ErrorCode::LimitExceeded, path.string() + ": out of memory reading the file");
  }
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!in) return makeError(ErrorCode::BadData, path.string() + ": read failed");
  return decodePng(bytes, path.string());
}

}  // namespace warpvis::image
