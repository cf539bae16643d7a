// Frame encoding cost: median JPEG encode time, size and error (PSNR of the decoded frame
// against the original) at quality 50/80/95 with 4:2:0 and 4:4:4 chroma, PNG for comparison,
// and the throughput of the encoder pool with 1 and 2 threads. Printed as markdown tables.
//
//   build/dev/bench/warpvis_bench_encode [--quick] [--image FILE.png] [--repeats N]
//
// --image takes a rendered frame (e.g. `warpvis render ... -o /tmp/frame.png`), which is what
// the daemon encodes; without it a synthetic 640x480 frame stands in: a dark background, a
// smooth coloured volume and sharp grid-boundary edges, the two things JPEG trades off.

#include <warpvis/encode/Encode.h>
#include <warpvis/encode/EncoderPool.h>
#include <warpvis/image/Compare.h>
#include <warpvis/image/Png.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

image::Image syntheticFrame(int w, int h) {
  image::Image img = image::Image::blank(w, h);
  const double cx = 0.5 * w, cy = 0.55 * h, r = 0.38 * std::min(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[3] = 255;
      const double dx = (x - cx) / r, dy = (y - cy) / r, d = std::sqrt(dx * dx + dy * dy);
      if (d > 1.0 || x > 0.78 * w) continue;  // grid boundary: a sharp edge against the background
      const double v = 0.5 + 0.5 * std::cos(5.0 * d + 0.7 * dx * dy);
      p[0] = image::toUnorm8(0.25 + 0.6 * v * v);
      p[1] = image::toUnorm8(0.1 + 0.7 * (1.0 - d) * v);
      p[2] = image::toUnorm8(0.55 - 0.35 * v);
    }
  }
  return img;
}

void encodeTable(const image::Image& img, int repeats) {
  std::printf("\n## Encode, %dx%d, median of %d\n\n", img.width, img.height, repeats);
  std::printf("| format | quality | subsampling | encode ms | bytes | bits/pixel | PSNR dB | decode ms |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  struct Case {
    ImageEncoding format;
    int quality;
    encode::Subsampling subsampling;
  };
  std::vector<Case> cases;
  for (int q : {50, 80, 95}) {
    for (auto s : {encode::Subsampling::S420, encode::Subsampling::S444}) cases.push_back({ImageEncoding::Jpeg, q, s});
  }
  cases.push_back({ImageEncoding::Png, 0, encode::Subsampling::S444});
  for (const Case& c : cases) {
    encode::EncodeOptions o;
    o.format = c.format;
    o.quality = c.format == ImageEncoding::Png ? 80 : c.quality;
    o.subsampling = c.subsampling;
    std::vector<double> times, decodeTimes;
    encode::Encoded last;
    for (int i = 0; i <= repeats; ++i) {  // the first run (handle set-up, cold caches) is not timed
      auto e = encode::encode(img, o);
      if (!e) {
        std::printf("(encode failed: %s)\n", e.error().message.c_str());
        return;
      }
      if (i > 0) times.push_back(e->seconds);
      last = std::move(*e);
    }
    double psnr = INFINITY;
    if (c.format == ImageEncoding::Jpeg) {
      image::Image decoded;
      for (int i = 0; i <= repeats; ++i) {
        const auto t0 = Clock::now();
        auto d = encode::decodeJpeg(last.bytes);
        if (i > 0) decodeTimes.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        if (d) decoded = std::move(*d);
      }
      if (auto cmp = image::compareImages(img, decoded)) psnr = cmp->psnr;
    }
    const double bpp = 8.0 * static_cast<double>(last.bytes.size()) / (static_cast<double>(img.width) * img.height);
    if (c.format == ImageEncoding::Png) {
      std::printf("| png | - | - | %.2f | %zu | %.3f | exact | - |\n", 1e3 * median(times), last.bytes.size(), bpp);
    } else {
      std::printf("| jpeg | %d | %s | %.2f | %zu | %.3f | %.2f | %.2f |\n", c.quality, encode::toString(c.subsampling),
                  1e3 * median(times), last.bytes.size(), bpp, psnr, 1e3 * median(decodeTimes));
    }
    std::fflush(stdout);
  }
}

// Frames per second through the pool: `frames` submissions of one shared image, timed from the
// first submit to the last callback.
void poolTable(const image::Image& img, int frames) {
  std::printf("\n## Encoder pool, %dx%d JPEG q80 4:2:0, %d frames\n\n", img.width, img.height, frames);
  std::printf("| threads | wall s | frames/s | ms/frame per thread |\n|---|---|---|---|\n");
  auto shared = std::make_shared<const image::Image>(img);
  for (int threads : {1, 2}) {
    encode::EncoderPool pool(threads);
    std::mutex m;
    std::condition_variable cv;
    int done = 0, failed = 0;
    const auto t0 = Clock::now();
    for (int i = 0; i < frames; ++i) {
      pool.submit(shared, {}, [&](Result<encode::Encoded> r) {
        std::lock_guard lock(m);
        ++done;
        if (!r) ++failed;
        cv.notify_one();
      });
    }
    std::unique_lock lock(m);
    cv.wait(lock, [&] { return done == frames; });
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("| %d | %.3f | %.1f | %.2f |%s\n", threads, wall, frames / wall, 1e3 * wall * threads / frames,
                failed ? " (some failed)" : "");
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  int repeats = 0;
  std::string imagePath;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    if (!std::strcmp(argv[i], "--image") && i + 1 < argc) imagePath = argv[++i];
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
  }
  if (repeats == 0) repeats = quick ? 5 : 31;
  image::Image img;
  if (!imagePath.empty()) {
    auto r = image::readPng(imagePath);
    if (!r) {
      std::printf("--image: %s\n", r.error().message.c_str());
      return 1;
    }
    img = std::move(*r);
  } else {
    img = syntheticFrame(640, 480);
  }
  std::printf("# warpvis encode benchmark (%s, %u hardware threads)\n",
              imagePath.empty() ? "synthetic 640x480 frame" : imagePath.c_str(), std::thread::hardware_concurrency());
  encodeTable(img, repeats);
  poolTable(img, quick ? 40 : 400);
  return 0;
}
