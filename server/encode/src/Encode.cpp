#include <warpvis/encode/Encode.h>
#include <warpvis/image/Png.h>

#include <chrono>
#include <string>
#include <turbojpeg.h>

namespace warpvis::encode {

namespace {

using Clock = std::chrono::steady_clock;

// One compressor and one decompressor per thread, created on first use and destroyed when the
// thread exits. A tjhandle carries the state of the image in progress, so sharing one between
// threads would need a lock around every frame; a handle per thread costs a few kB and no lock.
class ThreadHandles {
 public:
  ThreadHandles() = default;
  ThreadHandles(const ThreadHandles&) = delete;
  ThreadHandles& operator=(const ThreadHandles&) = delete;
  ~ThreadHandles() {
    if (mCompress) tjDestroy(mCompress);
    if (mDecompress) tjDestroy(mDecompress);
  }
  tjhandle compressor() {
    if (!mCompress) mCompress = tjInitCompress();
    return mCompress;
  }
  tjhandle decompressor() {
    if (!mDecompress) mDecompress = tjInitDecompress();
    return mDecompress;
  }
  // After a failed call a handle can keep state of the bad stream (a later, valid JPEG was seen
  // to fail with "Unsupported marker" on a reused handle), so a failure costs the handle and the
  // next call starts from a fresh one.
  void dropCompressor() {
    if (mCompress) tjDestroy(mCompress);
    mCompress = nullptr;
  }
  void dropDecompressor() {
    if (mDecompress) tjDestroy(mDecompress);
    mDecompress = nullptr;
  }

 private:
  tjhandle mCompress = nullptr;
  tjhandle mDecompress = nullptr;
};

ThreadHandles& handles() {
  thread_local ThreadHandles h;
  return h;
}

int toTurbo(Subsampling s) {
  switch (s) {  // no default: -Wswitch names a new enumerator here
    case Subsampling::S444: return TJSAMP_444;
    case Subsampling::S422: return TJSAMP_422;
    case Subsampling::S420: return TJSAMP_420;
    case Subsampling::Gray: return TJSAMP_GRAY;
  }
  return TJSAMP_420;
}

std::string libraryMessage(tjhandle h) {
  const char* m = h ? tjGetErrorStr2(h) : nullptr;
  return m ? std::string(m) : std::string("unknown TurboJPEG error");
}

Result<Encoded> encodeJpeg(const image::Image& img, const EncodeOptions& options) {
  if (img.width > kMaxJpegSide || img.height > kMaxJpegSide) {
    return makeError(ErrorCode::LimitExceeded, "image size " + std::to_string(img.width) + "x" +
                                                   std::to_string(img.height) + " exceeds JPEG's limit of " +
                                                   std::to_string(kMaxJpegSide) + " per side");
  }
  tjhandle h = handles().compressor();
  if (!h) return makeError(ErrorCode::Internal, "TurboJPEG compressor: " + libraryMessage(nullptr));
  const int samp = toTurbo(options.subsampling);
  // tjBufSize is the worst case for any content, so with NOREALLOC the library writes into our
  // vector and never allocates a buffer of its own that we would have to tjFree.
  const unsigned long capacity = tjBufSize(img.width, img.height, samp);
  if (capacity == static_cast<unsigned long>(-1)) {
    return makeError(ErrorCode::Internal, "tjBufSize: " + libraryMessage(nullptr));
  }
  Encoded out;
  out.format = ImageEncoding::Jpeg;
  out.width = img.width;
  out.height = img.height;
  out.bytes.resize(capacity);
  unsigned char* dst = out.bytes.data();
  unsigned long size = capacity;
  const auto t0 = Clock::now();
  // RGBX reads 4 bytes per pixel and ignores the fourth: alpha is dropped without a copy.
  const int rc = tjCompress2(h, img.rgba.data(), img.width, img.width * 4, img.height, TJPF_RGBX, &dst, &size, samp,
                             options.quality, TJFLAG_NOREALLOC);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (rc != 0) {
    Error error = makeError(ErrorCode::Internal, "JPEG encoding failed: " + libraryMessage(h));
    handles().dropCompressor();
    return error;
  }
  out.bytes.resize(size);
  return out;
}

Result<Encoded> encodePngFrame(const image::Image& img) {
  const auto t0 = Clock::now();
  auto bytes = image::encodePng(img);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!bytes) return bytes.error();
  return Encoded{ImageEncoding::Png, std::move(*bytes), seconds, img.width, img.height};
}

}  // namespace

Result<void> checkImage(const image::Image& img) {
  if (img.width < 1 || img.height < 1) {
    return makeError(ErrorCode::InvalidArgument, "image size " + std::to_string(img.width) + "x" +
                                                     std::to_string(img.height) +
                                                     " is empty: width and height must be at least 1");
  }
  const std::size_t expected = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4;
  if (img.rgba.size() != expected) {
    return makeError(ErrorCode::InvalidArgument, "image rgba holds " + std::to_string(img.rgba.size()) + " bytes; " +
                                                     std::to_string(img.width) + "x" + std::to_string(img.height) +
                                                     " RGBA8 needs " + std::to_string(expected));
  }
  return {};
}

const char* toString(Subsampling subsampling) {
  switch (subsampling) {
    case Subsampling::S444: return "444";
    case Subsampling::S422: return "422";
    case Subsampling::S420: return "420";
    case Subsampling::Gray: return "gray";
  }
  return "?";
}

Result<Subsampling> parseSubsampling(std::string_view text) {
  for (Subsampling s : {Subsampling::S444, Subsampling::S422, Subsampling::S420, Subsampling::Gray}) {
    if (text == toString(s)) return s;
  }
  return makeError(ErrorCode::InvalidArgument,
                   "subsampling \"" + std::string(text) + "\" is not one of \"444\", \"422\", \"420\", \"gray\"");
}

std::optional<EncodeOptions> stillOptions(const EncodeOptions& options) {
  if (!isVideo(options.format) || !options.video.still) return std::nullopt;
  EncodeOptions still;
  still.format = *options.video.still;
  still.quality = options.video.stillQuality;
  still.subsampling = Subsampling::S444;  // a still is looked at: full chroma
  return still;
}

Result<void> validate(const EncodeOptions& options) {
  switch (options.format) {
    case ImageEncoding::Jpeg:
    case ImageEncoding::Png: break;
    case ImageEncoding::H264:
    case ImageEncoding::Vp9: {
      const VideoOptions& v = options.video;
      const int maxCrf = options.format == ImageEncoding::H264 ? kMaxCrfH264 : kMaxCrfVp9;
      if (v.crf < 0 || v.crf > maxCrf) {
        return makeError(ErrorCode::InvalidArgument, "crf " + std::to_string(v.crf) + " is outside 0.." +
                                                         std::to_string(maxCrf) + " (" + toString(options.format) +
                                                         ")");
      }
      if (v.bitrateKbps < 0 || v.bitrateKbps > kMaxBitrateKbps) {
        return makeError(ErrorCode::InvalidArgument, "bitrate_kbps " + std::to_string(v.bitrateKbps) +
                                                         " is outside 0.." + std::to_string(kMaxBitrateKbps));
      }
      if (v.still && *v.still != ImageEncoding::Jpeg && *v.still != ImageEncoding::Png) {
        return makeError(ErrorCode::InvalidArgument,
                         std::string("still ") + toString(*v.still) + " is not jpeg, png or none");
      }
      if (v.stillQuality < kMinQuality || v.stillQuality > kMaxQuality) {
        return makeError(ErrorCode::InvalidArgument, "still_quality " + std::to_string(v.stillQuality) +
                                                         " is outside " + std::to_string(kMinQuality) + ".." +
                                                         std::to_string(kMaxQuality));
      }
      break;
    }
    default:
      return makeError(ErrorCode::InvalidArgument,
                       "format " + std::to_string(static_cast<int>(options.format)) + " is not jpeg, png, h264 or vp9");
  }
  if (options.quality < kMinQuality || options.quality > kMaxQuality) {
    return makeError(ErrorCode::InvalidArgument, "quality " + std::to_string(options.quality) + " is outside " +
                                                     std::to_string(kMinQuality) + ".." + std::to_string(kMaxQuality));
  }
  switch (options.subsampling) {
    case Subsampling::S444:
    case Subsampling::S422:
    case Subsampling::S420:
    case Subsampling::Gray: return {};
  }
  return makeError(ErrorCode::InvalidArgument, "subsampling " + std::to_string(static_cast<int>(options.subsampling)) +
                                                   " is not one of 444, 422, 420, gray");
}

Result<Encoded> encode(const image::Image& img, const EncodeOptions& options) {
  if (auto ok = validate(options); !ok) return ok.error();
  if (isVideo(options.format)) {
    return makeError(ErrorCode::InvalidArgument,
                     std::string(toString(options.format)) + " frames belong to a stream: a VideoStream encodes them");
  }
  if (auto ok = checkImage(img); !ok) return ok.error();
  return options.format == ImageEncoding::Png ? encodePngFrame(img) : encodeJpeg(img, options);
}

Result<image::Image> decodeJpeg(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return makeError(ErrorCode::BadData, "JPEG: no data");
  tjhandle h = handles().decompressor();
  if (!h) return makeError(ErrorCode::Internal, "TurboJPEG decompressor: " + libraryMessage(nullptr));
  const auto size = static_cast<unsigned long>(bytes.size());
  int width = 0, height = 0, samp = 0, colorspace = 0;
  if (tjDecompressHeader3(h, bytes.data(), size, &width, &height, &samp, &colorspace) != 0) {
    Error error = makeError(ErrorCode::BadData, "JPEG header: " + libraryMessage(h));
    handles().dropDecompressor();
    return error;
  }
  if (width < 1 || height < 1) {
    // TurboJPEG 2.1 can report success with a 0x0 size when the stream ends before the frame
    // header, and leaves the handle mid-stream.
    handles().dropDecompressor();
    return makeError(ErrorCode::BadData, "JPEG header: the data ends before the frame header (truncated?)");
  }
  if (width > kMaxJpegSide || height > kMaxJpegSide || std::int64_t{width} * height > kMaxJpegPixels) {
    return makeError(ErrorCode::LimitExceeded, "JPEG size " + std::to_string(width) + "x" + std::to_string(height) +
                                                   " exceeds the limit of " + std::to_string(kMaxJpegPixels) +
                                                   " pixels");
  }
  image::Image img = image::Image::blank(width, height);
  // STOPONWARNING: libjpeg only warns about a truncated stream and fills the rest with grey;
  // a frame cut short must be an error. LIMITSCANS refuses progressive files with absurd scan
  // counts, which otherwise take minutes to decode (a cheap denial of service).
  if (tjDecompress2(h, bytes.data(), size, img.rgba.data(), width, width * 4, height, TJPF_RGBA,
                    TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS) != 0) {
    Error error = makeError(ErrorCode::BadData, "JPEG data: " + libraryMessage(h));
    handles().dropDecompressor();
    return error;
  }
  return img;
}

}  // namespace warpvis::encode
