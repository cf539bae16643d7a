#include <warpvis/encode/Video.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <mutex>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace warpvis::encode {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxVideoSide = 8192;

std::string avMessage(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;

AVCodecID codecId(ImageEncoding codec) {
  return codec == ImageEncoding::H264 ? AV_CODEC_ID_H264 : AV_CODEC_ID_VP9;
}

// RGBA ↔ Y'CbCr 4:2:0 with BT.709's matrix, full range (0..255, as JPEG's): what the stream
// declares. Limited range (16..235) would cap the round trip near 50 dB before any coding.
void setBt709(SwsContext* sws, bool toYuv, bool yuvFullRange) {
  const int* coefficients = sws_getCoefficients(SWS_CS_ITU709);
  const int rgb = 1, yuv = yuvFullRange ? 1 : 0;
  sws_setColorspaceDetails(sws, coefficients, toYuv ? rgb : yuv, coefficients, toYuv ? yuv : rgb, 0, 1 << 16, 1 << 16);
}

// libav* print their progress and statistics to stderr by default; errors reach callers as
// messages, so only libav's own errors are left in the log.
void quietLibav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

int even(int n) {
  return n + (n & 1);
}

}  // namespace

const char* encoderName(ImageEncoding codec) {
  return codec == ImageEncoding::H264 ? "libx264" : codec == ImageEncoding::Vp9 ? "libvpx-vp9" : "";
}

bool videoEncoderAvailable(ImageEncoding codec) {
  return isVideo(codec) && avcodec_find_encoder_by_name(encoderName(codec)) != nullptr;
}

const char* videoContainer(ImageEncoding codec) {
  return codec == ImageEncoding::H264 ? "mp4" : codec == ImageEncoding::Vp9 ? "webm" : nullptr;
}

// ---------------------------------------------------------------------------------------------
struct VideoEncoder::State {
  CodecContextPtr context;
  FramePtr frame;  // the converted picture, reused frame to frame
  PacketPtr packet;
  SwsPtr sws;
  int codedWidth = 0, codedHeight = 0;  // even for H.264
  image::Image padded;                  // an odd-sized image widened by its last row / column
};

VideoEncoder::VideoEncoder(std::unique_ptr<State> state, const VideoSettings& settings)
    : mState(std::move(state)), mSettings(settings) {}

VideoEncoder::~VideoEncoder() = default;

Result<std::unique_ptr<VideoEncoder>> VideoEncoder::open(const VideoSettings& s) {
  EncodeOptions check;
  check.format = s.codec;
  check.video = s.rate;
  if (!isVideo(s.codec)) {
    return makeError(ErrorCode::InvalidArgument, std::string(toString(s.codec)) + " is not a video codec");
  }
  if (auto ok = validate(check); !ok) return ok.error();
  if (s.width < 1 || s.height < 1 || s.width > kMaxVideoSide || s.height > kMaxVideoSide) {
    return makeError(ErrorCode::InvalidArgument, "video size " + std::to_string(s.width) + "x" +
                                                     std::to_string(s.height) + " is outside 1.." +
                                                     std::to_string(kMaxVideoSide) + " per side");
  }
  quietLibav();
  const AVCodec* codec = avcodec_find_encoder_by_name(encoderName(s.codec));
  if (!codec) {
    return makeError(ErrorCode::Unavailable,
                     std::string("this FFmpeg has no ") + encoderName(s.codec) + " encoder for " + toString(s.codec));
  }
  auto st = std::make_unique<State>();
  const bool h264 = s.codec == ImageEncoding::H264;
  st->codedWidth = h264 ? even(s.width) : s.width;
  st->codedHeight = h264 ? even(s.height) : s.height;
  st->context.reset(avcodec_alloc_context3(codec));
  st->frame.reset(av_frame_alloc());
  st->packet.reset(av_packet_alloc());
  if (!st->context || !st->frame || !st->packet) return makeError(ErrorCode::Internal, "libavcodec: out of memory");
  AVCodecContext* c = st->context.get();
  c->width = st->codedWidth;
  c->height = st->codedHeight;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, kVideoFps};
  c->framerate = AVRational{kVideoFps, 1};
  c->gop_size = kVideoKeyframeInterval;
  c->max_b_frames = 0;
  // One thread per stream: the encoder pool runs streams of several sessions side by side, and
  // a frame split over threads would come out later (x264's frame threads add a frame of delay).
  c->thread_count = 1;
  c->colorspace = AVCOL_SPC_BT709;
  c->color_primaries = AVCOL_PRI_BT709;
  c->color_trc = AVCOL_TRC_BT709;
  c->color_range = AVCOL_RANGE_JPEG;
  if (s.rate.bitrateKbps > 0) {
    c->bit_rate = std::int64_t{s.rate.bitrateKbps} * 1000;
    // A one-second buffer: the bitrate holds over any second of interaction, a keyframe may
    // still take several frames' share.
    c->rc_max_rate = c->bit_rate;
    c->rc_buffer_size = static_cast<int>(std::min<std::int64_t>(c->bit_rate, INT32_MAX));
  }
  AVDictionary* options = nullptr;
  if (h264) {
    // The preset that keeps a 720p frame under 10 ms on one core (bench/VideoBench.cpp).
    av_dict_set(&options, "preset", "superfast", 0);
    av_dict_set(&options, "tune", "zerolatency", 0);
    av_dict_set(&options, "forced-idr", "1", 0);  // a requested keyframe is an IDR: decodable alone
    if (s.rate.bitrateKbps == 0) av_dict_set(&options, "crf", std::to_string(s.rate.crf).c_str(), 0);
  } else {
    av_dict_set(&options, "deadline", "realtime", 0);
    av_dict_set(&options, "cpu-used", "8", 0);  // libvpx's fastest realtime speed that keeps quality
    av_dict_set(&options, "lag-in-frames", "0", 0);
    av_dict_set(&options, "auto-alt-ref", "0", 0);  // no hidden frames: one visible packet a frame
    av_dict_set(&options, "row-mt", "0", 0);
    if (s.rate.bitrateKbps == 0) {
      av_dict_set(&options, "crf", std::to_string(s.rate.crf).c_str(), 0);
      c->bit_rate = 0;  // with crf: constant quality, no target
    }
  }
  const int rc = avcodec_open2(c, codec, &options);
  av_dict_free(&options);
  if (rc < 0) {
    return makeError(ErrorCode::Internal, std::string(encoderName(s.codec)) + " did not open at " +
                                              std::to_string(s.width) + "x" + std::to_string(s.height) + ": " +
                                              avMessage(rc));
  }
  AVFrame* f = st->frame.get();
  f->format = AV_PIX_FMT_YUV420P;
  f->width = st->codedWidth;
  f->height = st->codedHeight;
  f->colorspace = AVCOL_SPC_BT709;
  f->color_range = AVCOL_RANGE_JPEG;
  if (int e = av_frame_get_buffer(f, 0); e < 0) return makeError(ErrorCode::Internal, "libavutil: " + avMessage(e));
  st->sws.reset(sws_getContext(st->codedWidth, st->codedHeight, AV_PIX_FMT_RGBA, st->codedWidth, st->codedHeight,
                               AV_PIX_FMT_YUV420P, SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
  if (!st->sws) return makeError(ErrorCode::Internal, "libswscale: no RGBA to YUV 4:2:0 conversion");
  setBt709(st->sws.get(), /*toYuv=*/true, /*yuvFullRange=*/true);
  if (st->codedWidth != s.width || st->codedHeight != s.height) {
    st->padded = image::Image::blank(st->codedWidth, st->codedHeight);
  }
  return std::unique_ptr<VideoEncoder>(new VideoEncoder(std::move(st), s));
}

Result<Encoded> VideoEncoder::encode(const image::Image& image, bool keyframe) {
  if (auto ok = checkImage(image); !ok) return ok.error();
  if (image.width != mSettings.width || image.height != mSettings.height) {
    return makeError(ErrorCode::InvalidArgument, "frame " + std::to_string(image.width) + "x" +
                                                     std::to_string(image.height) + " does not match the stream's " +
                                                     std::to_string(mSettings.width) + "x" +
                                                     std::to_string(mSettings.height));
  }
  State& st = *mState;
  const auto t0 = Clock::now();
  const image::Image* source = &image;
  if (!st.padded.rgba.empty()) {
    // Widen by the last column and row (no new edge for the codec to spend bits on).
    for (int y = 0; y < st.codedHeight; ++y) {
      const int sy = std::min(y, image.height - 1);
      std::memcpy(st.padded.pixel(0, y), image.pixel(0, sy), std::size_t(image.width) * 4);
      for (int x = image.width; x < st.codedWidth; ++x)
        std::memcpy(st.padded.pixel(x, y), image.pixel(image.width - 1, sy), 4);
    }
    source = &st.padded;
  }
  if (int e = av_frame_make_writable(st.frame.get()); e < 0) {
    return makeError(ErrorCode::Internal, "libavutil: " + avMessage(e));
  }
  const std::uint8_t* planes[1] = {source->rgba.data()};
  const int strides[1] = {source->width * 4};
  sws_scale(st.sws.get(), planes, strides, 0, source->height, st.frame->data, st.frame->linesize);
  AVFrame* f = st.frame.get();
  f->pts = mFrames;
  const bool key = keyframe || mFrames == 0;
  f->pict_type = key ? AV_PICTURE_TYPE_I : AV_PICTURE_TYPE_NONE;
  if (int e = avcodec_send_frame(st.context.get(), f); e < 0) {
    return makeError(ErrorCode::Internal, std::string(encoderName(mSettings.codec)) + ": " + avMessage(e));
  }
  Encoded out;
  out.format = mSettings.codec;
  out.width = image.width;
  out.height = image.height;
  const int e = avcodec_receive_packet(st.context.get(), st.packet.get());
  if (e < 0) {
    // Zero latency means a packet per frame: a held frame would show a step late.
    return makeError(ErrorCode::Internal, std::string(encoderName(mSettings.codec)) +
                                              " held the frame back instead of encoding it: " + avMessage(e));
  }
  out.bytes.assign(st.packet->data, st.packet->data + st.packet->size);
  out.keyframe = (st.packet->flags & AV_PKT_FLAG_KEY) != 0;
  av_packet_unref(st.packet.get());
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  ++mFrames;
  return out;
}

// ---------------------------------------------------------------------------------------------
Result<Encoded> VideoStream::encode(const image::Image& image, const EncodeOptions& options, bool keyframe) {
  if (!isVideo(options.format)) return encode::encode(image, options);
  if (auto ok = checkImage(image); !ok) return ok.error();
  const VideoSettings settings{options.format, image.width, image.height, options.video};
  if (!mEncoder || !(mEncoder->settings() == settings)) {
    mEncoder.reset();  // a failed open leaves no encoder: the next frame tries again
    auto opened = VideoEncoder::open(settings);
    if (!opened) return opened.error();
    mEncoder = std::move(*opened);
  }
  return mEncoder->encode(image, keyframe);
}

// ---------------------------------------------------------------------------------------------
struct VideoDecoder::State {
  CodecContextPtr context;
  FramePtr frame;
  PacketPtr packet;
  SwsPtr sws;
  int swsWidth = 0, swsHeight = 0;
  AVPixelFormat swsFormat = AV_PIX_FMT_NONE;
};

VideoDecoder::VideoDecoder(std::unique_ptr<State> state) : mState(std::move(state)) {}
VideoDecoder::~VideoDecoder() = default;

Result<std::unique_ptr<VideoDecoder>> VideoDecoder::open(ImageEncoding codec) {
  if (!isVideo(codec)) {
    return makeError(ErrorCode::InvalidArgument, std::string(toString(codec)) + " is not a video codec");
  }
  quietLibav();
  const AVCodec* decoder = avcodec_find_decoder(codecId(codec));
  if (!decoder)
    return makeError(ErrorCode::Unavailable, std::string("this FFmpeg has no ") + toString(codec) + " decoder");
  auto st = std::make_unique<State>();
  st->context.reset(avcodec_alloc_context3(decoder));
  st->frame.reset(av_frame_alloc());
  st->packet.reset(av_packet_alloc());
  if (!st->context || !st->frame || !st->packet) return makeError(ErrorCode::Internal, "libavcodec: out of memory");
  st->context->thread_count = 1;
  st->context->flags |= AV_CODEC_FLAG_LOW_DELAY;
  // A damaged or unreferenced packet is an error, not a concealed picture.
  st->context->err_recognition = AV_EF_EXPLODE;
  if (int e = avcodec_open2(st->context.get(), decoder, nullptr); e < 0) {
    return makeError(ErrorCode::Internal, std::string(toString(codec)) + " decoder: " + avMessage(e));
  }
  return std::unique_ptr<VideoDecoder>(new VideoDecoder(std::move(st)));
}

Result<image::Image> VideoDecoder::decode(std::span<const std::uint8_t> packet, int width, int height) {
  State& st = *mState;
  if (packet.empty()) return makeError(ErrorCode::BadData, "an empty video packet");
  if (int e = av_new_packet(st.packet.get(), static_cast<int>(packet.size())); e < 0) {
    return makeError(ErrorCode::Internal, "libavcodec: " + avMessage(e));
  }
  std::memcpy(st.packet->data, packet.data(), packet.size());
  const int sent = avcodec_send_packet(st.context.get(), st.packet.get());
  av_packet_unref(st.packet.get());
  if (sent < 0) return makeError(ErrorCode::BadData, "the video packet does not decode: " + avMessage(sent));
  const int got = avcodec_receive_frame(st.context.get(), st.frame.get());
  if (got < 0) return makeError(ErrorCode::BadData, "the video packet gave no picture: " + avMessage(got));
  AVFrame* f = st.frame.get();
  if ((f->decode_error_flags != 0) || (f->flags & AV_FRAME_FLAG_CORRUPT)) {
    av_frame_unref(f);
    return makeError(ErrorCode::BadData, "the video packet decoded to a damaged picture (a missing reference)");
  }
  const auto format = static_cast<AVPixelFormat>(f->format);
  if (!st.sws || st.swsWidth != f->width || st.swsHeight != f->height || st.swsFormat != format) {
    // Chroma interpolated at every pixel (full_chroma_int), as libjpeg-turbo's fancy upsampling
    // does: nearest-neighbour chroma alone capped the round trip of a rendered frame at 56.6 dB
    // before any coding (59.0 with it; ffmpeg's psnr filter on a 720p Blunt Fin frame).
    st.sws.reset(sws_getContext(f->width, f->height, format, f->width, f->height, AV_PIX_FMT_RGBA,
                                SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr));
    if (!st.sws) return makeError(ErrorCode::Internal, "libswscale: no conversion of the decoded picture to RGBA");
    setBt709(st.sws.get(), /*toYuv=*/false, /*yuvFullRange=*/f->color_range == AVCOL_RANGE_JPEG);
    st.swsWidth = f->width;
    st.swsHeight = f->height;
    st.swsFormat = format;
  }
  image::Image out = image::Image::blank(f->width, f->height);
  std::uint8_t* planes[1] = {out.rgba.data()};
  const int strides[1] = {out.width * 4};
  sws_scale(st.sws.get(), f->data, f->linesize, 0, f->height, planes, strides);
  av_frame_unref(f);
  if (width > 0 && height > 0 && (width < out.width || height < out.height)) {
    image::Image cropped = image::Image::blank(std::min(width, out.width), std::min(height, out.height));
    for (int y = 0; y < cropped.height; ++y) {
      std::memcpy(cropped.pixel(0, y), out.pixel(0, y), std::size_t(cropped.width) * 4);
    }
    return cropped;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
struct VideoFileWriter::State {
  AVFormatContext* format = nullptr;
  AVStream* stream = nullptr;
  PacketPtr packet;
  std::string path;
  bool headerWritten = false;
  ~State() {
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

VideoFileWriter::VideoFileWriter(std::unique_ptr<State> state) : mState(std::move(state)) {}

VideoFileWriter::~VideoFileWriter() {
  if (!mFinished) (void)finish();
}

Result<std::unique_ptr<VideoFileWriter>> VideoFileWriter::create(const std::string& path, ImageEncoding codec,
                                                                 int width, int height, int fps) {
  const char* container = videoContainer(codec);
  if (!container) {
    return makeError(ErrorCode::InvalidArgument, std::string(toString(codec)) + " is not a video codec");
  }
  if (width < 1 || height < 1 || fps < 1) {
    return makeError(ErrorCode::InvalidArgument, "video file " + std::to_string(width) + "x" + std::to_string(height) +
                                                     " at " + std::to_string(fps) + " fps: sizes and rate must be ≥ 1");
  }
  quietLibav();
  auto st = std::make_unique<State>();
  st->path = path;
  if (int e = avformat_alloc_output_context2(&st->format, nullptr, container, path.c_str()); e < 0 || !st->format) {
    return makeError(ErrorCode::Internal, std::string("libavformat has no ") + container + " muxer: " + avMessage(e));
  }
  st->stream = avformat_new_stream(st->format, nullptr);
  st->packet.reset(av_packet_alloc());
  if (!st->stream || !st->packet) return makeError(ErrorCode::Internal, "libavformat: out of memory");
  AVCodecParameters* par = st->stream->codecpar;
  par->codec_type = AVMEDIA_TYPE_VIDEO;
  par->codec_id = codecId(codec);
  par->width = width;
  par->height = height;
  par->format = AV_PIX_FMT_YUV420P;
  par->color_space = AVCOL_SPC_BT709;
  par->color_primaries = AVCOL_PRI_BT709;
  par->color_trc = AVCOL_TRC_BT709;
  par->color_range = AVCOL_RANGE_JPEG;
  st->stream->time_base = AVRational{1, fps};
  st->stream->avg_frame_rate = AVRational{fps, 1};
  if (int e = avio_open(&st->format->pb, path.c_str(), AVIO_FLAG_WRITE); e < 0) {
    return makeError(ErrorCode::Unavailable, path + ": cannot be created: " + avMessage(e));
  }
  return std::unique_ptr<VideoFileWriter>(new VideoFileWriter(std::move(st)));
}

Result<void> VideoFileWriter::write(std::span<const std::uint8_t> packet, bool keyframe) {
  State& st = *mState;
  if (mFinished) return makeError(ErrorCode::InvalidArgument, st.path + ": written after it was finished");
  if (mFrames == 0 && !keyframe) {
    return makeError(ErrorCode::InvalidArgument, st.path + ": the first packet is not a keyframe");
  }
  if (packet.empty()) return makeError(ErrorCode::InvalidArgument, st.path + ": an empty packet");
  const AVRational frameBase{1, st.stream->avg_frame_rate.num};
  if (!st.headerWritten) {
    // The MP4 muxer takes the SPS and PPS from the first (Annex B) packet: no extradata needed.
    if (int e = avformat_write_header(st.format, nullptr); e < 0) {
      return makeError(ErrorCode::Unavailable, st.path + ": writing the header failed: " + avMessage(e));
    }
    st.headerWritten = true;
  }
  if (int e = av_new_packet(st.packet.get(), static_cast<int>(packet.size())); e < 0) {
    return makeError(ErrorCode::Internal, "libavcodec: " + avMessage(e));
  }
  std::memcpy(st.packet->data, packet.data(), packet.size());
  st.packet->stream_index = st.stream->index;
  st.packet->pts = st.packet->dts = av_rescale_q(mFrames, frameBase, st.stream->time_base);
  st.packet->duration = av_rescale_q(1, frameBase, st.stream->time_base);
  if (keyframe) st.packet->flags |= AV_PKT_FLAG_KEY;
  const int e = av_interleaved_write_frame(st.format, st.packet.get());  // takes the packet's data
  if (e < 0)
    return makeError(ErrorCode::Unavailable,
                     st.path + ": writing frame " + std::to_string(mFrames) + " failed: " + avMessage(e));
  ++mFrames;
  return {};
}

Result<void> VideoFileWriter::finish() {
  State& st = *mState;
  if (mFinished) return {};
  mFinished = true;
  if (!st.headerWritten) return makeError(ErrorCode::InvalidArgument, st.path + ": no frame was written");
  if (int e = av_write_trailer(st.format); e < 0) {
    return makeError(ErrorCode::Unavailable, st.path + ": writing the trailer failed: " + avMessage(e));
  }
  if (int e = avio_closep(&st.format->pb); e < 0) {
    return makeError(ErrorCode::Unavailable, st.path + ": closing failed: " + avMessage(e));
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
Result<VideoFileInfo> probeVideoFile(const std::string& path) {
  quietLibav();
  AVFormatContext* raw = nullptr;
  if (int e = avformat_open_input(&raw, path.c_str(), nullptr, nullptr); e < 0) {
    return makeError(ErrorCode::BadData, path + ": not a video file libavformat reads: " + avMessage(e));
  }
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> format(
      raw, [](AVFormatContext* f) { avformat_close_input(&f); });
  if (int e = avformat_find_stream_info(format.get(), nullptr); e < 0) {
    return makeError(ErrorCode::BadData, path + ": no stream information: " + avMessage(e));
  }
  const int index = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (index < 0) return makeError(ErrorCode::BadData, path + ": has no video stream");
  const AVStream* stream = format->streams[index];
  VideoFileInfo info;
  info.container = format->iformat->name;
  info.codec = avcodec_get_name(stream->codecpar->codec_id);
  info.width = stream->codecpar->width;
  info.height = stream->codecpar->height;
  if (stream->duration != AV_NOPTS_VALUE) info.seconds = double(stream->duration) * av_q2d(stream->time_base);
  PacketPtr packet(av_packet_alloc());
  while (av_read_frame(format.get(), packet.get()) >= 0) {
    if (packet->stream_index == index) {
      ++info.frames;
      if (packet->flags & AV_PKT_FLAG_KEY) ++info.keyframes;
    }
    av_packet_unref(packet.get());
  }
  if (info.seconds == 0.0 && format->duration != AV_NOPTS_VALUE) info.seconds = double(format->duration) / AV_TIME_BASE;
  return info;
}

}  // namespace warpvis::encode
