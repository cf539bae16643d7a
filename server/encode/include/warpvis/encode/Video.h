#pragma once
// Video streams of rendered frames through FFmpeg's libavcodec (Debian's): H.264 by libx264
// (zero-latency tune: no B-frames, no lookahead, one packet out per frame in) and VP9 by libvpx
// (realtime deadline, no lag). Consecutive frames of an orbit or a playback differ little, so a
// stream spends most of its bytes on what changed; the price is state: every packet but a
// keyframe needs the packets before it, so a stream's frames are encoded one at a time, in
// order (EncoderPool runs a VideoStream's jobs so), and a packet that is encoded must be
// delivered.
//
// Pictures are converted by libswscale to 4:2:0 Y'CbCr, BT.709 full range (as JPEG's), which the
// stream says in its colour description so every decoder (the browser's WebCodecs, VideoDecoder here)
// converts back with the same matrix. H.264 4:2:0 needs an even size, and its header can crop
// only whole chroma samples: an odd side is padded by its last row or column, which the viewer
// crops (the frame header holds the asked size; VideoDecoder::decode takes it).
//
// libavcodec stays private: callers see Image, options, packets. Hardware encoders (NVENC,
// VA-API) would be another `encoderName` here: nothing else changes (docs/video.md).

#include <warpvis/core/ImageEncoding.h>
#include <warpvis/core/Result.h>
#include <warpvis/encode/Encode.h>
#include <warpvis/image/Image.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace warpvis::encode {

// The frame rate rate control plans for: a target bitrate is spent as bitrate / kVideoFps per
// frame, whatever the interaction's real rate (frames are timestamped by count, not by clock).
inline constexpr int kVideoFps = 30;
// A keyframe at least every this many frames (streams recover, files seek).
inline constexpr int kVideoKeyframeInterval = 300;

struct VideoSettings {
  ImageEncoding codec = ImageEncoding::H264;  // H264 or Vp9
  int width = 0, height = 0;
  VideoOptions rate;  // bitrateKbps / crf; the still fields are not the encoder's
  bool operator==(const VideoSettings& o) const {
    return codec == o.codec && width == o.width && height == o.height && rate.bitrateKbps == o.rate.bitrateKbps &&
           rate.crf == o.rate.crf;
  }
};

// The libavcodec encoder a codec uses ("libx264", "libvpx-vp9").
const char* encoderName(ImageEncoding codec);
// Whether this FFmpeg has that encoder (the daemon's `hello` lists the codecs it can stream).
bool videoEncoderAvailable(ImageEncoding codec);

class VideoEncoder {
 public:
  // InvalidArgument for a codec that is not video, a size < 1 or beyond 8192, or rates out of
  // range (validate()); Unavailable when this FFmpeg lacks the encoder.
  static Result<std::unique_ptr<VideoEncoder>> open(const VideoSettings& settings);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // The next packet of the stream: `image` (the settings' size) encoded, as a keyframe when
  // `keyframe` or when it is the stream's first. Encoded::seconds covers the conversion too.
  Result<Encoded> encode(const image::Image& image, bool keyframe);
  const VideoSettings& settings() const { return mSettings; }
  std::int64_t frames() const { return mFrames; }

  struct State;

 private:
  explicit VideoEncoder(std::unique_ptr<State> state, const VideoSettings& settings);
  std::unique_ptr<State> mState;
  VideoSettings mSettings;
  std::int64_t mFrames = 0;
};

// One session's video: its encoder, opened on the first frame and opened anew (a keyframe) when
// the codec, the size or the rate control changes. Not thread-safe: one job at a time
// (EncoderPool::submit with this stream).
class VideoStream {
 public:
  // A video format: the frame as the stream's next packet (a keyframe when `keyframe`, or when
  // the encoder was (re)opened). JPEG or PNG (the stream's still): encode(), the stream as it was.
  Result<Encoded> encode(const image::Image& image, const EncodeOptions& options, bool keyframe);
  // Frames encoded since the encoder was last opened (0: none yet).
  std::int64_t frames() const { return mEncoder ? mEncoder->frames() : 0; }

 private:
  std::unique_ptr<VideoEncoder> mEncoder;
};

// Decodes a stream's packets back to pictures: the tests' and benchmarks' independent check of
// what a viewer sees (libavcodec's own h264 and vp9 decoders, not the encoders' libraries).
class VideoDecoder {
 public:
  static Result<std::unique_ptr<VideoDecoder>> open(ImageEncoding codec);
  ~VideoDecoder();
  VideoDecoder(const VideoDecoder&) = delete;
  VideoDecoder& operator=(const VideoDecoder&) = delete;
  // The picture of one packet (RGBA8, alpha 255), cropped to width × height when given (an odd
  // size's padding). BadData when the packet does not decode — a delta packet whose references
  // the decoder never saw included.
  Result<image::Image> decode(std::span<const std::uint8_t> packet, int width = 0, int height = 0);

  struct State;

 private:
  explicit VideoDecoder(std::unique_ptr<State> state);
  std::unique_ptr<State> mState;
};

// A stream's packets in a file, without encoding them again (libavformat): H.264 in MP4, VP9 in
// WebM, one packet a frame at `fps`.
class VideoFileWriter {
 public:
  // The container from the codec (h264: mp4, vp9: webm); InvalidArgument for other codecs,
  // Unavailable when the file cannot be created (the path and the reason named).
  static Result<std::unique_ptr<VideoFileWriter>> create(const std::string& path, ImageEncoding codec, int width,
                                                         int height, int fps);
  ~VideoFileWriter();  // finishes the file if finish() was not called (errors then go unreported)
  VideoFileWriter(const VideoFileWriter&) = delete;
  VideoFileWriter& operator=(const VideoFileWriter&) = delete;
  // The first packet must be a keyframe (InvalidArgument otherwise: a file must start decodable).
  Result<void> write(std::span<const std::uint8_t> packet, bool keyframe);
  Result<void> finish();  // the trailer (an MP4's index); nothing may be written after it
  std::int64_t frames() const { return mFrames; }

  struct State;

 private:
  explicit VideoFileWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> mState;
  std::int64_t mFrames = 0;
  bool mFinished = false;
};

// What a video file holds, read back by libavformat: its first video stream's codec name
// ("h264", "vp9"), size, packets and keyframes (a file's frames, counted not estimated).
struct VideoFileInfo {
  std::string container;  // libavformat's name for it ("mov,mp4,m4a,3gp,3g2,mj2", "matroska,webm")
  std::string codec;
  int width = 0, height = 0;
  std::int64_t frames = 0, keyframes = 0;
  double seconds = 0.0;  // the stream's duration
};
Result<VideoFileInfo> probeVideoFile(const std::string& path);

// The container a codec's files use ("mp4", "webm"); nullptr for codecs that are not video.
const char* videoContainer(ImageEncoding codec);

}  // namespace warpvis::encode
