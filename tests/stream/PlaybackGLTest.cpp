// Playback through the GPU renderer: N steps make N scalar uploads and one warp build and
// upload; frames of steps k and k+1 differ as the data says (each closer to its own step's exact
// reference than to the other's, and within the accuracy bound of VolumeAccuracyGLTest); NaN is
// transparent in every scalar format; the transfer function's range is independent of the
// quantisation; a moving grid rebuilds its warp per step. Several zones (the pieces of a split
// grid, fixed or moving) play as one multi-zone volume, frame for frame what setVolumes and
// per-zone setScalars render, with each step's zone read once for all of its pieces.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/image/Compare.h>
#include <warpvis/render/ReferenceRenderer.h>
#include <warpvis/stream/MovingShell.h>
#include <warpvis/stream/Playback.h>
#include <warpvis/stream/RenderUpload.h>
#include <warpvis/warp/Seams.h>
#include <warpvis/warp/WarpError.h>

#include "../render/VolumeTestScenes.h"
#include "GlTestContext.h"
#include "TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace warpvis::stream {
namespace {

constexpr int kWidth = 128, kHeight = 96;

grid::ShellSectorParams smallShell() {
  grid::ShellSectorParams p;
  p.dims = {40, 40, 14};
  return p;
}

// The shell with the orbiting blobs at `steps` times 0.6 apart (the blobs move visibly).
std::shared_ptr<MemoryStepSource> blobSeries(std::size_t steps) {
  auto zone = grid::makeShellSector(smallShell());
  EXPECT_TRUE(zone);
  auto m = std::make_shared<MemoryStepSource>("blobs", std::vector<grid::Zone>{*zone});
  for (std::size_t s = 0; s < steps; ++s) {
    EXPECT_TRUE(m->publish(0.6 * double(s), {grid::OrbitingBlobs::demo().sample(*zone, 0.6 * double(s))}));
  }
  return m;
}

render::Scene blobScene(const grid::Zone& zone, double lo, double hi) {
  render::Scene s = test::fittedScene(zone.bounds(), lo, hi, kWidth, kHeight);
  auto tf = render::preset("hue", lo, hi, 0.9);
  EXPECT_TRUE(tf);
  s.transfer = *tf;
  s.transfer.opacity = {{lo, 0.1}, {hi, 0.9}};
  s.background = {0.1, 0.1, 0.1, 1.0};
  return render::resolveScene(s, zone.bounds());
}

// The moving shell's scene: one camera for all steps, fitted to a box that holds every step's grid.
render::Scene movingShellScene(const grid::Zone& first) {
  render::Scene scene = blobScene(first, 0.0, 1.0);
  scene.camera = render::fitCamera({glm::dvec3(-4.5), glm::dvec3(4.5)}, {0.6, 0.5, 1.0}, {0.0, 1.0, 0.0},
                                   double(kWidth) / kHeight, render::Projection::Perspective, 30.0, 0.95);
  return scene;
}

PlaybackOptions playbackOptions(ScalarFormat format, const grid::Aabb& box) {
  PlaybackOptions o;
  o.prefetch.format = format;
  o.prefetch.memoryBudget = std::size_t{64} << 20;
  o.warp.resolution = warp::resolutionForBudget(box, 64 * 64 * 64);
  return o;
}

double rmse(const image::Image& a, const image::Image& b) {
  auto c = image::compareImages(a, b);
  EXPECT_TRUE(c) << c.error().message;
  return c ? c->rmse : 1e9;
}

TEST(PlaybackGLTest, NStepsMakeNScalarUploadsAndOneWarpUpload) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  constexpr std::size_t kSteps = 12;
  auto src = blobSeries(kSteps);
  const grid::Zone zone = *src->readGrid(0, 0);
  for (ScalarFormat f : {ScalarFormat::Float32, ScalarFormat::Unorm16, ScalarFormat::Unorm8}) {
    auto r = render::VolumeRenderer::create();
    ASSERT_TRUE(r) << r.error().message;
    auto play = Playback::create(src, **r, playbackOptions(f, zone.bounds()));
    ASSERT_TRUE(play) << play.error().message;
    const render::Scene scene = blobScene(zone, 0.0, 1.0);
    image::Image previous;
    for (std::size_t s = 0; s < kSteps; ++s) {
      auto frame = (*play)->renderStep(s, scene);
      ASSERT_TRUE(frame) << frame.error().message;
      if (s > 0) {
        EXPECT_GT(rmse(frame->image, previous), 0.5) << "step " << s << " looks like the one before";
      }
      previous = std::move(frame->image);
      // A second frame of the same step uploads nothing.
      ASSERT_TRUE((*play)->renderStep(s, scene));
    }
    const render::UploadCounters& c = (*r)->counters();
    EXPECT_EQ(c.warpUploads, 1u) << toString(f);
    EXPECT_EQ(c.scalarUploads, kSteps) << toString(f);
    EXPECT_EQ(c.scalarBytes, kSteps * static_cast<std::size_t>(zone.dims().nodes()) * bytesPerValue(f));
    EXPECT_EQ((*play)->stats().warpBuilds, 1u);
    EXPECT_EQ((*play)->stats().steps, 2 * kSteps);
    EXPECT_TRUE((*play)->stats().failed.empty());
  }
}

TEST(PlaybackGLTest, FramesOfStepsKAndK1DifferAsTheDataSays) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto src = blobSeries(4);
  auto zone = std::make_shared<const grid::Zone>(*src->readGrid(0, 0));
  const std::size_t k = 1;
  const render::Scene scene = blobScene(*zone, 0.0, 1.0);
  const PlaybackOptions options = playbackOptions(ScalarFormat::Float32, zone->bounds());

  // The exact reference of both steps, with the warp's predicted error (VolumeAccuracyGLTest).
  auto w = warp::buildWarp(*zone, options.warp);
  ASSERT_TRUE(w);
  const warp::WarpError e = warp::measureError(*zone, *w, warp::pack(*w, warp::Storage::Unorm16), {100'000, 1, 0});
  const render::WarpErrorField field{w->box, w->res.nx, w->res.ny, w->res.nz, e.localMax};
  std::vector<image::Image> reference;
  std::vector<double> allowed;
  for (std::size_t s : {k, k + 1}) {
    auto values = src->read(s, 0);
    ASSERT_TRUE(values);
    auto ref = render::renderReference(scene, *zone, *values, {0, &field});
    ASSERT_TRUE(ref) << ref.error().message;
    double sq = 0.0;
    for (float b : ref->bound) sq += double(b) * double(b);
    allowed.push_back(2.0 * 255.0 * std::sqrt(sq / double(ref->bound.size())) + 1.0);
    reference.push_back(std::move(ref->image));
  }
  ASSERT_GT(rmse(reference[0], reference[1]), 3.0) << "the steps must differ for the test to mean anything";

  for (ScalarFormat f : {ScalarFormat::Float32, ScalarFormat::Unorm8}) {
    auto r = render::VolumeRenderer::create();
    ASSERT_TRUE(r);
    PlaybackOptions o = options;
    o.prefetch.format = f;
    o.prefetch.firstStep = k;
    auto play = Playback::create(src, **r, o);
    ASSERT_TRUE(play) << play.error().message;
    for (std::size_t i = 0; i < 2; ++i) {
      auto frame = (*play)->renderStep(k + i, scene);
      ASSERT_TRUE(frame) << frame.error().message;
      const double own = rmse(frame->image, reference[i]), other = rmse(frame->image, reference[1 - i]);
      EXPECT_LT(own, other) << toString(f) << " step " << k + i << " is closer to the other step's reference";
      if (f == ScalarFormat::Float32) {
        EXPECT_LE(own, allowed[i]) << "step " << k + i << " against its reference";
      }
      std::printf("  %s step %zu: RMSE %.3f to its reference (allowed %.3f), %.3f to the other step's\n", toString(f),
                  k + i, own, allowed[i], other);
    }
  }
}

TEST(PlaybackGLTest, NanIsTransparentInEveryFormat) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = std::make_shared<const grid::Zone>(*grid::makeShellSector(smallShell()));
  std::vector<float> values = grid::OrbitingBlobs::demo().sample(*zone, 0.0);
  std::vector<float> filled = values;
  for (std::size_t n = 0; n < values.size(); ++n) {
    if (zone->coords()[n].x > 0.5) {
      values[n] = std::numeric_limits<float>::quiet_NaN();
      filled[n] = 0.0f;  // what a NaN would look like if code 0 were read as the range's low end
    }
  }
  render::Scene scene = blobScene(*zone, 0.0, 1.0);
  scene.transfer.opacity = {{0.0, 0.8}, {1.0, 0.9}};  // low values opaque: a mishandled NaN shows
  auto w = test::buildWarpOrDie(*zone, 64);
  auto r = render::VolumeRenderer::create();
  ASSERT_TRUE(r);
  ASSERT_TRUE((*r)->setVolume(zone, w));
  ASSERT_TRUE((*r)->setScalars(values, 0));
  auto floatFrame = (*r)->render(scene);
  ASSERT_TRUE(floatFrame) << floatFrame.error().message;
  ASSERT_TRUE((*r)->setScalars(filled, 1));
  auto filledFrame = (*r)->render(scene);
  ASSERT_TRUE(filledFrame);
  ASSERT_GT(rmse(floatFrame->image, filledFrame->image), 5.0) << "the NaN region must matter";
  for (ScalarFormat f : {ScalarFormat::Unorm8, ScalarFormat::Unorm16}) {
    auto p = prepareStep(values, f, finiteRange(values));
    ASSERT_TRUE(p);
    p->step = 2 + static_cast<std::size_t>(f);
    ASSERT_TRUE(p->nanCode);
    ASSERT_TRUE((*r)->setScalars(toUpload(*p)));
    auto frame = (*r)->render(scene);
    ASSERT_TRUE(frame) << frame.error().message;
    EXPECT_NE(frame->stats.variant.find("SCALAR_MISSING"), std::string::npos) << frame->stats.variant;
    const double e = rmse(frame->image, floatFrame->image);
    EXPECT_LT(e, 2.0) << toString(f) << ": NaN handled differently from float";
    std::printf("  %s with NaN: RMSE %.3f against float (%.3f if NaN were the low end)\n", toString(f), e,
                rmse(filledFrame->image, floatFrame->image));
  }
}

TEST(PlaybackGLTest, TransferFunctionRangeIsIndependentOfTheQuantisation) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto zone = std::make_shared<const grid::Zone>(*grid::makeShellSector(smallShell()));
  const std::vector<float> values = grid::OrbitingBlobs::demo().sample(*zone, 0.3);
  const ValueRange data = finiteRange(values);
  // A transfer function over the upper part of the data only, and one beyond it.
  for (double lo : {data.lo + 0.4 * (data.hi - data.lo), data.lo - 0.5}) {
    const render::Scene scene = blobScene(*zone, lo, data.hi + 0.1);
    auto w = test::buildWarpOrDie(*zone, 64);
    auto r = render::VolumeRenderer::create();
    ASSERT_TRUE(r && (*r)->setVolume(zone, w) && (*r)->setScalars(values, 0));
    auto ref = (*r)->render(scene);
    ASSERT_TRUE(ref);
    for (ScalarFormat f : {ScalarFormat::Unorm16, ScalarFormat::Float32, ScalarFormat::Unorm8}) {
      auto p = prepareStep(values, f, data);
      ASSERT_TRUE(p);
      p->step = 10 + static_cast<std::size_t>(f);
      ASSERT_TRUE((*r)->setScalars(toUpload(*p)));
      auto frame = (*r)->render(scene);
      ASSERT_TRUE(frame) << frame.error().message;
      const double e = rmse(frame->image, ref->image);
      EXPECT_LT(e, f == ScalarFormat::Unorm8 ? 2.0 : 0.5) << toString(f) << " with the transfer function from " << lo;
    }
  }
}

TEST(PlaybackGLTest, AMovingGridRebuildsItsWarpPerStep) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  MovingShellParams mp;
  mp.steps = 5;
  mp.angularVelocity = 0.8;
  auto src = std::make_shared<MovingShellSource>(mp);
  auto r = render::VolumeRenderer::create();
  ASSERT_TRUE(r);
  const grid::Zone first = *src->readGrid(0, 0);
  PlaybackOptions o = playbackOptions(ScalarFormat::Unorm8, first.bounds());
  o.warp.resolution = {48, 48, 32};
  auto play = Playback::create(src, **r, o);
  ASSERT_TRUE(play) << play.error().message;
  const render::Scene scene = movingShellScene(first);
  image::Image previous;
  for (std::size_t s = 0; s < 5; ++s) {
    auto frame = (*play)->renderStep(s, scene);
    ASSERT_TRUE(frame) << frame.error().message;
    if (s > 0) {
      EXPECT_GT(rmse(frame->image, previous), 0.5);
    }
    previous = std::move(frame->image);
  }
  EXPECT_EQ((*play)->stats().warpBuilds, 5u);
  EXPECT_EQ((*r)->counters().warpUploads, 5u);
  EXPECT_EQ((*r)->counters().scalarUploads, 5u);
  // Scrubbing back to a recent step takes its warp from the cache.
  ASSERT_TRUE((*play)->renderStep(3, scene));
  EXPECT_EQ((*play)->stats().warpBuilds, 5u);
  EXPECT_EQ((*play)->stats().warpCacheHits, 1u);
  EXPECT_GT((*play)->stats().warpBuildSeconds, 0.0);
}

// The moving shell as files, a grid every two steps (a .p3d naming its grid per step): one warp
// build per grid generation, the steps between on the grid already shown, every frame that of
// the step's own grid — the same frames as the in-memory source of the same motion gives.
TEST(PlaybackGLTest, AMovingGridFromFilesBuildsOneWarpPerGeneration) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  test::TempDir dir;
  MovingShellParams mp;
  mp.steps = 6;
  mp.angularVelocity = 0.8;
  auto descriptor = writeMovingShellPlot3d(dir.path(), "shell", mp, 2);
  ASSERT_TRUE(descriptor) << descriptor.error().message;
  auto data = dataset::openDataset(*descriptor);
  ASSERT_TRUE(data) << data.error().message;
  ASSERT_EQ((*data)->gridGenerations(), 3u);
  auto files = DatasetStepSource::create(std::shared_ptr<const dataset::Dataset>(std::move(*data)), 0);
  ASSERT_TRUE(files);
  auto src = std::shared_ptr<const StepSource>(std::move(*files));
  ASSERT_TRUE(src->movingGrid());
  auto r = render::VolumeRenderer::create();
  ASSERT_TRUE(r);
  const grid::Zone first = *src->readGrid(0, 0);
  PlaybackOptions o = playbackOptions(ScalarFormat::Float32, first.bounds());
  o.warp.resolution = {48, 48, 32};
  auto play = Playback::create(src, **r, o);
  ASSERT_TRUE(play) << play.error().message;
  const render::Scene scene = movingShellScene(first);
  for (std::size_t s = 0; s < 6; ++s) {
    auto frame = (*play)->renderStep(s, scene);
    ASSERT_TRUE(frame) << frame.error().message;
    // The step's own grid and values, handed to a renderer of its own.
    auto grid = std::make_shared<const grid::Zone>(*src->readGrid(s, 0));
    warp::BuildParams params = o.warp;
    auto w = warp::buildWarp(*grid, params);
    ASSERT_TRUE(w);
    auto direct = render::VolumeRenderer::create();
    ASSERT_TRUE(direct);
    ASSERT_TRUE((*direct)->setVolume(grid, std::make_shared<const warp::Warp>(std::move(*w))));
    auto values = src->read(s, 0);
    ASSERT_TRUE(values);
    ASSERT_TRUE((*direct)->setScalars(*values, s));
    render::Scene own = scene;
    own.step = s;
    auto expected = (*direct)->render(own);
    ASSERT_TRUE(expected);
    EXPECT_EQ(rmse(frame->image, expected->image), 0.0) << "step " << s;
  }
  EXPECT_EQ((*play)->stats().warpBuilds, 3u);
  EXPECT_EQ((*play)->stats().gridsUnchanged, 3u);
  EXPECT_EQ((*r)->counters().warpUploads, 3u);
}

// The shell's node range cut in two along i: two abutting pieces.
std::vector<PieceStepSource::Piece> halves(const grid::Dims& dims) {
  const auto parts = grid::halveRange(grid::NodeRange::whole(dims), 0);
  return {{0, parts[0], nullptr}, {0, parts[1], nullptr}};
}

// What the pieces of `source` at `step` render as when handed to the renderer directly: the
// pieces' warps from one budget (as Playback builds them), setVolumes, setScalars per piece.
Result<image::Image> directFrame(const PieceStepSource& source, std::size_t step, const render::Scene& scene,
                                 std::int64_t budget) {
  std::vector<std::shared_ptr<const grid::Zone>> zones;
  std::vector<grid::Aabb> boxes;
  for (std::size_t k = 0; k < source.zoneCount(); ++k) {
    auto z = source.readGrid(step, k);
    if (!z) return z.error();
    zones.push_back(std::make_shared<const grid::Zone>(std::move(*z)));
    boxes.push_back(zones.back()->bounds());
  }
  const auto res = warp::resolutionsForBudget(boxes, budget);
  std::vector<render::ZoneVolume> volumes;
  for (std::size_t k = 0; k < zones.size(); ++k) {
    warp::BuildParams bp;
    bp.resolution = res[k];
    auto w = warp::buildWarp(*zones[k], bp);
    if (!w) return w.error();
    volumes.push_back({zones[k], std::make_shared<const warp::Warp>(std::move(*w))});
  }
  auto r = render::VolumeRenderer::create();
  if (!r) return r.error();
  if (auto ok = (*r)->setVolumes(std::move(volumes)); !ok) return ok.error();
  for (std::size_t k = 0; k < zones.size(); ++k) {
    auto v = source.read(step, k);
    if (!v) return v.error();
    if (auto ok = (*r)->setScalars(k, *v, step); !ok) return ok.error();
  }
  render::Scene sc = scene;
  sc.step = step;
  auto frame = (*r)->render(sc);
  if (!frame) return frame.error();
  return std::move(frame->image);
}

TEST(PlaybackGLTest, SeveralZonesPlayAsOneVolumeFrameForFrame) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  constexpr std::size_t kSteps = 3;
  auto blobs = blobSeries(kSteps);
  auto pieces = PieceStepSource::create(blobs, halves(blobs->dims(0)));
  ASSERT_TRUE(pieces) << pieces.error().message;
  std::shared_ptr<PieceStepSource> src(std::move(*pieces));
  const grid::Zone whole = *blobs->readGrid(0, 0);
  const render::Scene scene = blobScene(whole, 0.0, 1.0);
  PlaybackOptions o = playbackOptions(ScalarFormat::Float32, whole.bounds());

  auto r = render::VolumeRenderer::create();
  ASSERT_TRUE(r);
  auto play = Playback::create(src, **r, o);
  ASSERT_TRUE(play) << play.error().message;
  ASSERT_EQ((*play)->zones().size(), 2u);
  EXPECT_EQ((*play)->box().lo, whole.bounds().lo);
  EXPECT_EQ((*play)->box().hi, whole.bounds().hi);
  for (std::size_t s = 0; s < kSteps; ++s) {
    auto frame = (*play)->renderStep(s, scene);
    ASSERT_TRUE(frame) << frame.error().message;
    auto direct = directFrame(*src, s, scene, o.warp.resolution.voxels());
    ASSERT_TRUE(direct) << direct.error().message;
    EXPECT_EQ(rmse(frame->image, *direct), 0.0) << "step " << s;
  }
  const render::UploadCounters& c = (*r)->counters();
  EXPECT_EQ(c.warpUploads, 2u) << "one warp per zone, once";
  EXPECT_EQ(c.scalarUploads, 2 * kSteps);
  EXPECT_EQ((*play)->stats().warpBuilds, 1u);
  // Each step read its zone once for both pieces (the direct frames read it again, once each).
  EXPECT_EQ(src->innerReads(), 2 * kSteps);

  // Quantised steps of several zones: one range over both, the prepared texels uploaded as they
  // are — the frame of a direct render whose renderer quantises the same values (the one
  // quantiser, over the zones one after another).
  for (ScalarFormat f : {ScalarFormat::Unorm16, ScalarFormat::Unorm8}) {
    auto rq = render::VolumeRenderer::create();
    ASSERT_TRUE(rq);
    auto q = Playback::create(src, **rq, playbackOptions(f, whole.bounds()));
    ASSERT_TRUE(q) << q.error().message;
    render::Scene quantised = scene;
    quantised.scalarPrecision = f;
    for (std::size_t s = 0; s < kSteps; ++s) {
      auto frame = (*q)->renderStep(s, scene);
      ASSERT_TRUE(frame) << frame.error().message;
      auto direct = directFrame(*src, s, quantised, o.warp.resolution.voxels());
      ASSERT_TRUE(direct) << direct.error().message;
      EXPECT_EQ(rmse(frame->image, *direct), 0.0) << toString(f) << " step " << s;
    }
    const auto nodes = std::uint64_t(src->dims(0).nodes() + src->dims(1).nodes());
    EXPECT_EQ((*rq)->counters().scalarBytes, kSteps * nodes * bytesPerValue(f)) << "the prepared texels, no more";
  }
}

TEST(PlaybackGLTest, MovingPiecesRebuildTheirWarpsPerStep) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  MovingShellParams mp;
  mp.steps = 3;
  mp.angularVelocity = 0.8;
  auto moving = std::make_shared<MovingShellSource>(mp);
  auto pieces = PieceStepSource::create(moving, halves(moving->dims(0)));
  ASSERT_TRUE(pieces) << pieces.error().message;
  std::shared_ptr<PieceStepSource> src(std::move(*pieces));
  ASSERT_TRUE(src->movingGrid());
  auto r = render::VolumeRenderer::create();
  ASSERT_TRUE(r);
  const grid::Zone first = *moving->readGrid(0, 0);
  PlaybackOptions o = playbackOptions(ScalarFormat::Float32, first.bounds());
  o.warp.resolution = {40, 40, 24};
  auto play = Playback::create(src, **r, o);
  ASSERT_TRUE(play) << play.error().message;
  const render::Scene scene = movingShellScene(first);
  for (std::size_t s = 0; s < 3; ++s) {
    auto frame = (*play)->renderStep(s, scene);
    ASSERT_TRUE(frame) << frame.error().message;
    auto direct = directFrame(*src, s, scene, o.warp.resolution.voxels());
    ASSERT_TRUE(direct) << direct.error().message;
    EXPECT_EQ(rmse(frame->image, *direct), 0.0) << "step " << s;
  }
  EXPECT_EQ((*play)->stats().warpBuilds, 3u);
  EXPECT_EQ((*r)->counters().warpUploads, 6u) << "two zones a step";
}

}  // namespace
}  // namespace warpvis::stream
