// Video against JPEG on a sequence of rendered frames (PNG, lossless: what the renderer drew).
// For each encoding — JPEG q50/q80 one image a frame, H.264 and VP9 as one stream at constant
// quality and at target bitrates — the bytes per second at the sequence's frame rate, the PSNR
// of every decoded frame against its PNG (mean and worst), and the encode time per frame on one
// thread (colour conversion included, as the daemon pays it). Then, per codec, the cheapest
// constant quality whose mean PSNR reaches JPEG q80's: the bytes saved at equal PSNR.
//
//   build/dev/bench/warpvis_bench_video DIR [--fps 30] [--label TEXT]
//
// DIR holds the frames as *.png, in name order (bench/video.sh renders them with warpvis-client).

#include <warpvis/encode/Encode.h>
#include <warpvis/encode/Video.h>
#include <warpvis/image/Compare.h>
#include <warpvis/image/Png.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using namespace warpvis;
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

struct Case {
  std::string name;
  encode::EncodeOptions options;
};

struct Outcome {
  double bytesPerSecond = 0, meanPsnr = 0, worstPsnr = 0, encodeMs = 0, decodeMs = 0;
  bool ok = true;
};

Outcome run(const Case& c, const std::vector<image::Image>& frames, double fps) {
  Outcome out;
  encode::VideoStream stream;
  std::unique_ptr<encode::VideoDecoder> decoder;
  if (isVideo(c.options.format)) {
    auto d = encode::VideoDecoder::open(c.options.format);
    if (!d) {
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), d.error().message.c_str());
      out.ok = false;
      return out;
    }
    decoder = std::move(*d);
  }
  std::vector<double> encodeMs, decodeMs;
  double bytes = 0, psnrSum = 0;
  out.worstPsnr = 1e9;
  for (const image::Image& frame : frames) {
    auto packet = stream.encode(frame, c.options, false);
    if (!packet) {
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), packet.error().message.c_str());
      out.ok = false;
      return out;
    }
    encodeMs.push_back(packet->seconds * 1e3);
    bytes += double(packet->bytes.size());
    const auto t0 = Clock::now();
    auto back = decoder ? decoder->decode(packet->bytes, frame.width, frame.height) : encode::decodeJpeg(packet->bytes);
    decodeMs.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!back) {
      std::fprintf(stderr, "%s: %s\n", c.name.c_str(), back.error().message.c_str());
      out.ok = false;
      return out;
    }
    auto cmp = image::compareImages(*back, frame);
    const double p = cmp ? std::min(cmp->psnr, 99.0) : 0.0;
    psnrSum += p;
    out.worstPsnr = std::min(out.worstPsnr, p);
  }
  out.bytesPerSecond = bytes / (double(frames.size()) / fps);
  out.meanPsnr = psnrSum / double(frames.size());
  out.encodeMs = median(encodeMs);
  out.decodeMs = median(decodeMs);
  return out;
}

Case jpeg(int quality) {
  Case c{"JPEG q" + std::to_string(quality), {}};
  c.options.quality = quality;
  return c;
}

Case video(ImageEncoding codec, int crf, int kbps) {
  Case c;
  c.options.format = codec;
  c.options.video.crf = crf;
  c.options.video.bitrateKbps = kbps;
  c.name = std::string(codec == ImageEncoding::H264 ? "H.264" : "VP9") +
           (kbps ? " " + std::to_string(kbps) + " kbit/s" : " crf " + std::to_string(crf));
  return c;
}

void row(const Case& c, const Outcome& o, double jpegQ80) {
  std::printf("| %s | %.0f | %.2f | %.1f | %.1f | %.1f | %.2f | %.1f× |\n", c.name.c_str(), o.bytesPerSecond / 1e3,
              o.bytesPerSecond * 8 / 1e6, o.meanPsnr, o.worstPsnr, o.encodeMs, o.decodeMs, jpegQ80 / o.bytesPerSecond);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [--fps N] [--label TEXT]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  double fps = 30;
  std::string label = dir.filename().string();
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--fps") {
      fps = std::atof(argv[i + 1]);
    } else if (flag == "--label") {
      label = argv[i + 1];
    } else {
      std::fprintf(stderr, "unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".png") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<image::Image> frames;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto img = image::decodePng(bytes, f.string());
    if (!img) {
      std::fprintf(stderr, "%s\n", img.error().message.c_str());
      return 1;
    }
    frames.push_back(std::move(*img));
  }
  if (frames.empty()) {
    std::fprintf(stderr, "%s: no *.png frames\n", dir.c_str());
    return 1;
  }
  std::printf("\n## %s: %zu frames %dx%d at %.0f frames/s (%.1f s)\n\n", label.c_str(), frames.size(), frames[0].width,
              frames[0].height, fps, double(frames.size()) / fps);
  std::printf(
      "| encoding | kB/s | Mbit/s | PSNR mean dB | PSNR worst dB | encode ms/frame (1 thread) | decode ms "
      "| fewer bytes than JPEG q80 |\n|---|---|---|---|---|---|---|---|\n");
  const Outcome q50 = run(jpeg(50), frames, fps), q80 = run(jpeg(80), frames, fps);
  row(jpeg(50), q50, q80.bytesPerSecond);
  row(jpeg(80), q80, q80.bytesPerSecond);
  for (ImageEncoding codec : {ImageEncoding::H264, ImageEncoding::Vp9}) {
    for (int kbps : {1000, 4000}) {
      const Case c = video(codec, 26, kbps);
      const Outcome o = run(c, frames, fps);
      if (o.ok) row(c, o, q80.bytesPerSecond);
    }
    // Constant quality from fine to coarse: the default, and the cheapest at JPEG q80's PSNR.
    std::optional<std::pair<Case, Outcome>> equal;
    for (int crf : {14, 18, 22, 26, 30, 34}) {
      const Case c = video(codec, crf, 0);
      const Outcome o = run(c, frames, fps);
      if (!o.ok) continue;
      row(c, o, q80.bytesPerSecond);
      if (o.meanPsnr >= q80.meanPsnr) equal = {c, o};
    }
    if (equal) {
      std::printf("| **%s at JPEG q80's PSNR** (%s) | %.0f | %.2f | %.1f | %.1f | %.1f | %.2f | **%.1f×** |\n",
                  codec == ImageEncoding::H264 ? "H.264" : "VP9", equal->first.name.c_str(),
                  equal->second.bytesPerSecond / 1e3, equal->second.bytesPerSecond * 8 / 1e6, equal->second.meanPsnr,
                  equal->second.worstPsnr, equal->second.encodeMs, equal->second.decodeMs,
                  q80.bytesPerSecond / equal->second.bytesPerSecond);
    } else {
      std::printf("| %s: no crf tried reaches JPEG q80's %.1f dB | | | | | | | |\n",
                  codec == ImageEncoding::H264 ? "H.264" : "VP9", q80.meanPsnr);
    }
  }
  return 0;
}
