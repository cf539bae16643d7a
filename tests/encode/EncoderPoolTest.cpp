#include <warpvis/encode/EncoderPool.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>

namespace warpvis::encode {
namespace {

// A flat image whose colour encodes `id`, so each result can be matched to its job.
std::shared_ptr<const image::Image> flat(int id, int w = 48, int h = 32) {
  auto img = std::make_shared<image::Image>(image::Image::blank(w, h));
  for (std::size_t i = 0; i < img->rgba.size(); i += 4) {
    img->rgba[i] = static_cast<std::uint8_t>(id * 37 % 256);
    img->rgba[i + 1] = static_cast<std::uint8_t>(id * 11 % 256);
    img->rgba[i + 2] = static_cast<std::uint8_t>(id % 256);
    img->rgba[i + 3] = 255;
  }
  return img;
}

TEST(EncoderPool, ThreadCount) {
  EXPECT_EQ(EncoderPool(3).threads(), 3);
  EXPECT_GE(EncoderPool(0).threads(), 1);
  EXPECT_GE(EncoderPool(-2).threads(), 1);
}

TEST(EncoderPool, ManySubmittersAllComplete) {
  constexpr int kSubmitters = 4, kPerSubmitter = 50;
  std::atomic<int> done{0}, wrong{0};
  {
    EncoderPool pool(2);
    std::vector<std::thread> submitters;
    for (int s = 0; s < kSubmitters; ++s) {
      submitters.emplace_back([&, s] {
        for (int j = 0; j < kPerSubmitter; ++j) {
          const int id = s * kPerSubmitter + j;
          EncodeOptions o;
          o.quality = 90;
          o.subsampling = Subsampling::S444;
          pool.submit(flat(id), o, [&, id](Result<Encoded> r) {
            bool ok = false;
            if (r) {
              auto d = decodeJpeg(r->bytes);
              if (d && d->width == 48 && d->height == 32) {
                const std::uint8_t* p = d->pixel(20, 10);
                ok = std::abs(p[0] - id * 37 % 256) <= 3 && std::abs(p[1] - id * 11 % 256) <= 3 &&
                     std::abs(p[2] - id % 256) <= 3;
              }
            }
            if (!ok) ++wrong;
            ++done;
          });
        }
      });
    }
    for (auto& t : submitters) t.join();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (pool.pending() > 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_EQ(pool.pending(), 0u);
  }
  EXPECT_EQ(done.load(), kSubmitters * kPerSubmitter);
  EXPECT_EQ(wrong.load(), 0);
}

TEST(EncoderPool, BadJobsReportErrors) {
  std::atomic<int> nullImage{0}, badQuality{0};
  {
    EncoderPool pool(1);
    pool.submit(nullptr, {}, [&](Result<Encoded> r) {
      if (!r && r.error().code == ErrorCode::InvalidArgument) ++nullImage;
    });
    EncodeOptions o;
    o.quality = 0;
    pool.submit(flat(1), o, [&](Result<Encoded> r) {
      if (!r && r.error().message.find("quality") != std::string::npos) ++badQuality;
    });
    pool.submit(flat(2), {}, nullptr);  // no callback: encoded and dropped
    while (pool.pending() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(nullImage.load(), 1);
  EXPECT_EQ(badQuality.load(), 1);
}

// Destroying the pool with a long queue returns promptly; every job gets one callback, either
// its frame or the cancellation, and nothing leaks (the asan preset checks that).
TEST(EncoderPool, DestructorCancelsQueuedJobs) {
  constexpr int kJobs = 60;
  std::atomic<int> encoded{0}, cancelled{0}, other{0};
  auto big = flat(5, 1280, 960);
  const auto t0 = std::chrono::steady_clock::now();
  {
    EncoderPool pool(1);
    for (int i = 0; i < kJobs; ++i) {
      pool.submit(big, {}, [&](Result<Encoded> r) {
        if (r) {
          ++encoded;
        } else if (r.error().code == ErrorCode::Unavailable) {
          ++cancelled;
        } else {
          ++other;
        }
      });
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(encoded + cancelled + other, kJobs);
  EXPECT_EQ(other.load(), 0);
  EXPECT_GT(cancelled.load(), 0);  // one worker cannot have encoded 60 1280x960 frames before the destructor ran
  EXPECT_LT(seconds, 10.0);
}

}  // namespace
}  // namespace warpvis::encode
