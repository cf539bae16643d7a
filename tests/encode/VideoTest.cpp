// Video streams: encoded by libx264 / libvpx through libavcodec, decoded back by libavcodec's own
// h264 and vp9 decoders (another implementation than the encoders'), compared with the frames
// that went in. The frames are smooth fields with a moving feature, as an orbit or a playback
// of a volume makes.
#include <warpvis/encode/EncoderPool.h>
#include <warpvis/encode/Video.h>
#include <warpvis/image/Compare.h>

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <future>
#include <mutex>
#include <unistd.h>

namespace warpvis::encode {
namespace {

// Frame t of a smooth scene: a vertical gradient and a soft bright blob moving on a circle.
image::Image sceneFrame(int t, int w = 320, int h = 240) {
  image::Image img = image::Image::blank(w, h);
  const double cx = w * (0.5 + 0.25 * std::cos(t * 0.08)), cy = h * (0.5 + 0.25 * std::sin(t * 0.08));
  const double r = 0.18 * h;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double d2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (r * r);
      const double blob = std::exp(-d2);
      std::uint8_t* p = img.pixel(x, y);
      p[0] = image::toUnorm8(0.1 + 0.8 * blob);
      p[1] = image::toUnorm8(0.15 + 0.3 * double(y) / h + 0.5 * blob * blob);
      p[2] = image::toUnorm8(0.3 + 0.4 * double(x) / w - 0.2 * blob);
      p[3] = 255;
    }
  }
  return img;
}

EncodeOptions videoOptions(ImageEncoding codec, int crf = 26, int bitrateKbps = 0) {
  EncodeOptions o;
  o.format = codec;
  o.video.crf = crf;
  o.video.bitrateKbps = bitrateKbps;
  return o;
}

double psnr(const image::Image& a, const image::Image& b) {
  auto c = image::compareImages(a, b);
  EXPECT_TRUE(c) << (c ? "" : c.error().message);
  return c ? c->psnr : 0.0;
}

class VideoCodecTest : public ::testing::TestWithParam<ImageEncoding> {};

// Every frame decodes to within the bound of what went in, and the stream is far smaller than the
// frames as JPEG q80 (the reason to stream video). JPEG q80 of these frames measures ~40 dB;
// 33 dB per frame is the floor below which banding of the gradient shows.
TEST_P(VideoCodecTest, RoundTripWithinPsnrAndSmallerThanJpeg) {
  const ImageEncoding codec = GetParam();
  VideoStream stream;
  auto decoder = VideoDecoder::open(codec);
  ASSERT_TRUE(decoder) << decoder.error().message;
  std::size_t videoBytes = 0, jpegBytes = 0;
  double worst = 1e9, sum = 0;
  constexpr int kFrames = 48;
  for (int t = 0; t < kFrames; ++t) {
    const image::Image frame = sceneFrame(t);
    auto packet = stream.encode(frame, videoOptions(codec), false);
    ASSERT_TRUE(packet) << packet.error().message;
    EXPECT_EQ(packet->format, codec);
    EXPECT_EQ(packet->keyframe, t == 0) << "frame " << t;
    videoBytes += packet->bytes.size();
    auto jpeg = encode::encode(frame, EncodeOptions{});
    ASSERT_TRUE(jpeg);
    jpegBytes += jpeg->bytes.size();
    auto back = (*decoder)->decode(packet->bytes);
    ASSERT_TRUE(back) << "frame " << t << ": " << back.error().message;
    ASSERT_EQ(back->width, frame.width);
    ASSERT_EQ(back->height, frame.height);
    const double p = psnr(*back, frame);
    worst = std::min(worst, p);
    sum += p;
  }
  EXPECT_GE(worst, 33.0);
  EXPECT_GE(sum / kFrames, 36.0);
  EXPECT_LT(videoBytes * 4, jpegBytes) << "video " << videoBytes << " B, JPEG q80 " << jpegBytes << " B";
}

// A keyframe asked for is one, and a decoder that starts there (a viewer that joined late, a
// session whose stream was reset) decodes it and every frame after it.
TEST_P(VideoCodecTest, RequestedKeyframeStartsADecodableStream) {
  const ImageEncoding codec = GetParam();
  VideoStream stream;
  auto late = VideoDecoder::open(codec);
  ASSERT_TRUE(late);
  for (int t = 0; t < 12; ++t) {
    const image::Image frame = sceneFrame(t);
    auto packet = stream.encode(frame, videoOptions(codec), /*keyframe=*/t == 6);
    ASSERT_TRUE(packet) << packet.error().message;
    EXPECT_EQ(packet->keyframe, t == 0 || t == 6) << "frame " << t;
    if (t < 6) continue;
    auto back = (*late)->decode(packet->bytes);
    ASSERT_TRUE(back) << "frame " << t << ": " << back.error().message;
    EXPECT_GE(psnr(*back, frame), 33.0) << "frame " << t;
  }
}

// A new size (or codec settings) opens the encoder anew: its first packet is a keyframe of the new
// size, and an odd size comes out of the decoder as asked (H.264 pads it by its edge: cropped,
// the picture is the frame's).
TEST_P(VideoCodecTest, ResizeIsAKeyframeAndOddSizesSurvive) {
  const ImageEncoding codec = GetParam();
  VideoStream stream;
  ASSERT_TRUE(stream.encode(sceneFrame(0), videoOptions(codec), false));
  ASSERT_TRUE(stream.encode(sceneFrame(1), videoOptions(codec), false));
  EXPECT_EQ(stream.frames(), 2);
  auto decoder = VideoDecoder::open(codec);
  ASSERT_TRUE(decoder);
  for (int t = 0; t < 4; ++t) {
    const image::Image odd = sceneFrame(2 + t, 321, 181);
    auto packet = stream.encode(odd, videoOptions(codec), false);
    ASSERT_TRUE(packet) << packet.error().message;
    EXPECT_EQ(packet->keyframe, t == 0);
    auto back = (*decoder)->decode(packet->bytes, 321, 181);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->width, 321);
    EXPECT_EQ(back->height, 181);
    EXPECT_GE(psnr(*back, odd), 33.0);
  }
  // Another rate control is another encoder too.
  auto packet = stream.encode(sceneFrame(9, 321, 181), videoOptions(codec, 30), false);
  ASSERT_TRUE(packet);
  EXPECT_TRUE(packet->keyframe);
}

// A target bitrate is what the stream spends: two seconds at the nominal rate come to the target
// within the rate control's one-second buffer (and the first keyframe).
TEST_P(VideoCodecTest, TargetBitrateHolds) {
  const ImageEncoding codec = GetParam();
  VideoStream stream;
  constexpr int kKbps = 400, kFrames = 2 * kVideoFps;
  std::size_t bytes = 0;
  for (int t = 0; t < kFrames; ++t) {
    auto packet = stream.encode(sceneFrame(t * 3), videoOptions(codec, 26, kKbps), false);
    ASSERT_TRUE(packet) << packet.error().message;
    bytes += packet->bytes.size();
  }
  const double kbps = double(bytes) * 8.0 / 1000.0 / (double(kFrames) / kVideoFps);
  EXPECT_GT(kbps, 0.4 * kKbps);
  EXPECT_LT(kbps, 1.6 * kKbps);
}

INSTANTIATE_TEST_SUITE_P(Codecs, VideoCodecTest, ::testing::Values(ImageEncoding::H264, ImageEncoding::Vp9),
                         [](const auto& param) { return std::string(toString(param.param)); });

TEST(VideoOptions, RangesAreChecked) {
  EXPECT_TRUE(validate(videoOptions(ImageEncoding::H264, 51)));
  auto crf = validate(videoOptions(ImageEncoding::H264, 52));
  ASSERT_FALSE(crf);
  EXPECT_NE(crf.error().message.find("crf 52 is outside 0..51 (h264)"), std::string::npos) << crf.error().message;
  EXPECT_TRUE(validate(videoOptions(ImageEncoding::Vp9, 63)));
  EXPECT_FALSE(validate(videoOptions(ImageEncoding::Vp9, 64)));
  EXPECT_FALSE(validate(videoOptions(ImageEncoding::Vp9, 20, -1)));
  EncodeOptions still = videoOptions(ImageEncoding::H264);
  still.video.still = ImageEncoding::H264;
  EXPECT_FALSE(validate(still));
  // A video frame is not one image: encode() refuses it by name.
  auto single = encode::encode(sceneFrame(0), videoOptions(ImageEncoding::Vp9));
  ASSERT_FALSE(single);
  EXPECT_NE(single.error().message.find("vp9 frames belong to a stream"), std::string::npos);
  auto wrongSize = VideoEncoder::open({ImageEncoding::H264, 0, 10, {}});
  ASSERT_FALSE(wrongSize);
  EXPECT_EQ(wrongSize.error().code, ErrorCode::InvalidArgument);
}

TEST(VideoOptions, StillIsSharpJpegOrPngOrNone) {
  EncodeOptions o = videoOptions(ImageEncoding::H264);
  auto still = stillOptions(o);
  ASSERT_TRUE(still);
  EXPECT_EQ(still->format, ImageEncoding::Jpeg);
  EXPECT_EQ(still->quality, 90);
  EXPECT_EQ(still->subsampling, Subsampling::S444);
  o.video.still = ImageEncoding::Png;
  EXPECT_EQ(stillOptions(o)->format, ImageEncoding::Png);
  o.video.still.reset();
  EXPECT_FALSE(stillOptions(o));
  EXPECT_FALSE(stillOptions(EncodeOptions{}));  // JPEG frames are stills already
}

class VideoFileTest : public ::testing::TestWithParam<ImageEncoding> {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("warpvis-video-" + std::to_string(getpid()));
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

// The packets go into the codec's container unchanged; libavformat reads back every frame, its
// codec and size.
TEST_P(VideoFileTest, PacketsMuxIntoAFileThatReadsBack) {
  const ImageEncoding codec = GetParam();
  const std::string path = (dir / (std::string("orbit.") + videoContainer(codec))).string();
  VideoStream stream;
  auto writer = VideoFileWriter::create(path, codec, 320, 240, 24);
  ASSERT_TRUE(writer) << writer.error().message;
  constexpr int kFrames = 37;
  for (int t = 0; t < kFrames; ++t) {
    auto packet = stream.encode(sceneFrame(t), videoOptions(codec), t == 20);
    ASSERT_TRUE(packet);
    ASSERT_TRUE((*writer)->write(packet->bytes, packet->keyframe));
  }
  ASSERT_TRUE((*writer)->finish());
  auto info = probeVideoFile(path);
  ASSERT_TRUE(info) << info.error().message;
  EXPECT_EQ(info->codec, codec == ImageEncoding::H264 ? "h264" : "vp9");
  EXPECT_EQ(info->width, 320);
  EXPECT_EQ(info->height, 240);
  EXPECT_EQ(info->frames, kFrames);
  EXPECT_EQ(info->keyframes, 2);
  EXPECT_NEAR(info->seconds, kFrames / 24.0, 1.5 / 24.0);
}

TEST_P(VideoFileTest, BadUseIsRefusedByName) {
  const ImageEncoding codec = GetParam();
  VideoStream stream;
  ASSERT_TRUE(stream.encode(sceneFrame(0), videoOptions(codec), false));
  auto delta = stream.encode(sceneFrame(1), videoOptions(codec), false);
  ASSERT_TRUE(delta);
  const std::string path = (dir / (std::string("bad.") + videoContainer(codec))).string();
  auto writer = VideoFileWriter::create(path, codec, 320, 240, 24);
  ASSERT_TRUE(writer);
  auto first = (*writer)->write(delta->bytes, delta->keyframe);
  ASSERT_FALSE(first);
  EXPECT_NE(first.error().message.find("the first packet is not a keyframe"), std::string::npos);
  auto missing = VideoFileWriter::create((dir / "no-such-dir" / "x.webm").string(), codec, 320, 240, 24);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::Unavailable);
  EXPECT_NE(missing.error().message.find("no-such-dir/x.webm: cannot be created"), std::string::npos);
  auto notVideo = probeVideoFile((dir / "none.mp4").string());
  EXPECT_FALSE(notVideo);
}

INSTANTIATE_TEST_SUITE_P(Codecs, VideoFileTest, ::testing::Values(ImageEncoding::H264, ImageEncoding::Vp9),
                         [](const auto& param) { return std::string(toString(param.param)); });

// The pool runs a stream's frames one at a time in submission order, on any of its workers, with
// other sessions' JPEG frames between them: every packet decodes in the order the callbacks
// arrive, and a frame's picture is the one submitted at its place.
TEST(EncoderPoolVideo, AStreamsFramesRunInOrder) {
  constexpr int kFrames = 24;
  std::vector<image::Image> frames;
  for (int t = 0; t < kFrames; ++t) frames.push_back(sceneFrame(t * 4, 160, 120));
  auto stream = std::make_shared<VideoStream>();
  auto decoder = VideoDecoder::open(ImageEncoding::H264);
  ASSERT_TRUE(decoder);
  std::mutex mutex;
  std::condition_variable finished;
  std::vector<int> order;
  std::vector<double> quality;
  int jpegs = 0;
  {
    EncoderPool pool(3);
    for (int t = 0; t < kFrames; ++t) {
      pool.submit(stream, std::make_shared<const image::Image>(frames[t]), videoOptions(ImageEncoding::H264), false,
                  [&, t](Result<Encoded> r) {
                    std::lock_guard lock(mutex);
                    finished.notify_all();
                    order.push_back(t);
                    if (!r) {
                      ADD_FAILURE() << "frame " << t << ": " << r.error().message;
                      return quality.push_back(-1);
                    }
                    auto back = (*decoder)->decode(r->bytes);
                    if (!back) ADD_FAILURE() << "frame " << t << ": " << back.error().message;
                    quality.push_back(back ? psnr(*back, frames[t]) : -1);
                  });
      pool.submit(std::make_shared<const image::Image>(frames[t]), EncodeOptions{}, [&](Result<Encoded> r) {
        std::lock_guard lock(mutex);
        finished.notify_all();
        jpegs += r ? 1 : 0;
      });
    }
    // Destroying the pool would cancel what is still queued.
    std::unique_lock lock(mutex);
    finished.wait(lock, [&] { return order.size() == std::size_t(kFrames) && jpegs == kFrames; });
  }
  ASSERT_EQ(order.size(), std::size_t(kFrames));
  for (int t = 0; t < kFrames; ++t) {
    EXPECT_EQ(order[t], t);
    EXPECT_GE(quality[t], 33.0) << "frame " << t;
  }
  EXPECT_EQ(jpegs, kFrames);
}

TEST(EncoderPoolVideo, NullStreamIsAnError) {
  std::promise<Result<Encoded>> result;
  EncoderPool pool(1);
  pool.submit(std::shared_ptr<VideoStream>(), std::make_shared<const image::Image>(sceneFrame(0, 16, 16)),
              videoOptions(ImageEncoding::H264), false, [&](Result<Encoded> r) { result.set_value(std::move(r)); });
  Result<Encoded> r = result.get_future().get();
  std::optional<Error> error;
  if (!r) error = r.error();
  ASSERT_TRUE(error);
  EXPECT_EQ(error->code, ErrorCode::InvalidArgument);
}

}  // namespace
}  // namespace warpvis::encode
