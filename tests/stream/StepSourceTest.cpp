// StepSource: the checks every source shares (index range, a step's size against the grid, a
// series whose grid changes dims), a warpvis-raw series with a missing and a truncated step file
// (an error for that step, the others still read), and the in-memory and moving-grid sources.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/grid/RawDataset.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/stream/MovingShell.h>
#include <warpvis/stream/StepSource.h>

#include "StreamTestData.h"
#include "TempDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

namespace warpvis::stream {
namespace {

namespace fs = std::filesystem;

TEST(StepSource, RawSeriesWithMissingAndTruncatedStepsFailsOnlyThoseSteps) {
  test::TempDir dir;
  const fs::path descriptor = test::writeSeries(dir.path(), 6);
  fs::remove(dir.path() / test::stepFile(2));
  fs::resize_file(dir.path() / test::stepFile(4), 100);

  auto ds = dataset::openDataset(descriptor);
  ASSERT_TRUE(ds) << ds.error().message;
  auto src = DatasetStepSource::create(std::shared_ptr<const dataset::Dataset>(std::move(*ds)), 0);
  ASSERT_TRUE(src) << src.error().message;
  ASSERT_EQ((*src)->stepCount(), 6u);
  for (std::size_t s = 0; s < 6; ++s) {
    auto v = (*src)->read(s, 0);
    if (s == 2 || s == 4) {
      ASSERT_FALSE(v) << "step " << s << " should fail";
      EXPECT_NE(v.error().message.find("step " + std::to_string(s)), std::string::npos) << v.error().message;
    } else {
      ASSERT_TRUE(v) << v.error().message;
      EXPECT_EQ(*v, test::seriesValues(s));
    }
  }
  EXPECT_NE((*src)->read(4, 0).error().message.find(test::stepFile(4)), std::string::npos)
      << "the error names the truncated file: " << (*src)->read(4, 0).error().message;
}

TEST(StepSource, RefusesOutOfRangeIndices) {
  MemoryStepSource m("m", {test::smallZone()});
  ASSERT_TRUE(m.publish(0.0, {test::seriesValues(0)}));
  EXPECT_FALSE(m.read(1, 0));
  EXPECT_FALSE(m.read(0, 1));
  EXPECT_NE(m.read(1, 0).error().message.find("step 1"), std::string::npos);
}

TEST(StepSource, ALiveSeriesKeepsItsNewestStepsAndOnlyThem) {
  MemoryStepSource m("live", {test::smallZone()}, 3);
  for (std::size_t s = 0; s < 5; ++s) {
    auto index = m.publish(0.5 * double(s), {test::seriesValues(s)});
    ASSERT_TRUE(index);
    EXPECT_EQ(*index, s);
  }
  ASSERT_EQ(m.stepCount(), 5u);
  for (std::size_t s = 0; s < 5; ++s) {
    auto v = m.read(s, 0);
    if (s < 2) {
      EXPECT_TRUE(std::isnan(m.stepTime(s))) << "a dropped step keeps its index, not its time";
      ASSERT_FALSE(v) << "step " << s;
      EXPECT_EQ(v.error().code, ErrorCode::Unavailable);
      EXPECT_NE(v.error().message.find("step " + std::to_string(s) + " is no longer kept (the newest 3 steps are)"),
                std::string::npos)
          << v.error().message;
    } else {
      ASSERT_TRUE(v) << v.error().message;
      EXPECT_EQ(*v, test::seriesValues(s));
      EXPECT_EQ(m.stepTime(s), 0.5 * double(s));
    }
  }
}

TEST(StepSource, SeriesSharingStepIndicesPublishAtAnIndexAndLeaveGaps) {
  MemoryStepSource m("pressure", {test::smallZone()}, 2);
  ASSERT_TRUE(m.publishAt(1, 1.0, {test::seriesValues(1)}));
  auto at4 = m.publishAt(4, 4.0, {test::seriesValues(4)});
  ASSERT_TRUE(at4);
  EXPECT_EQ(*at4, 4u);
  ASSERT_EQ(m.stepCount(), 5u);
  for (std::size_t s : {0u, 2u, 3u}) {
    auto v = m.read(s, 0);
    ASSERT_FALSE(v) << "step " << s;
    EXPECT_EQ(v.error().code, ErrorCode::NotFound);
    EXPECT_NE(v.error().message.find("nothing was published at step " + std::to_string(s)), std::string::npos)
        << v.error().message;
    EXPECT_TRUE(std::isnan(m.stepTime(s)));
  }
  EXPECT_EQ(*m.read(1, 0), test::seriesValues(1));
  // Not after the last step, or not later in time: refused, the series unchanged.
  EXPECT_FALSE(m.publishAt(4, 5.0, {test::seriesValues(4)}));
  EXPECT_FALSE(m.publishAt(5, 4.0, {test::seriesValues(5)}));
  EXPECT_EQ(m.stepCount(), 5u);
  // The ring counts published steps only: a third one drops the oldest published (step 1).
  ASSERT_TRUE(m.publishAt(7, 7.0, {test::seriesValues(7)}));
  EXPECT_EQ(m.read(1, 0).error().code, ErrorCode::Unavailable);
  EXPECT_EQ(*m.read(4, 0), test::seriesValues(4));
  EXPECT_EQ(*m.read(7, 0), test::seriesValues(7));
}

// A reader returning the wrong count is refused by the base, whatever the reader.
class WrongSizeSource final : public StepSource {
 public:
  std::string name() const override { return "wrong"; }
  std::size_t zoneCount() const override { return 1; }
  grid::Dims dims(std::size_t) const override { return test::smallZone().dims(); }
  std::size_t stepCount() const override { return 2; }
  double stepTime(std::size_t s) const override { return double(s); }
  bool movingGrid() const override { return true; }

 protected:
  Result<std::vector<float>> readValues(std::size_t s, std::size_t) const override {
    return std::vector<float>(static_cast<std::size_t>(dims(0).nodes()) - s, 1.0f);
  }
  Result<grid::Zone> readZone(std::size_t s, std::size_t) const override {
    grid::ShearedBoxParams p;
    p.dims = s == 0 ? test::smallZone().dims() : grid::Dims{5, 5, 5};
    return grid::makeShearedBox(p);
  }
};

TEST(StepSource, RefusesAStepWhoseSizeDoesNotMatchTheGrid) {
  WrongSizeSource w;
  EXPECT_TRUE(w.read(0, 0));
  auto bad = w.read(1, 0);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::BadData);
  EXPECT_NE(bad.error().message.find("step 1"), std::string::npos) << bad.error().message;
}

TEST(StepSource, RefusesASeriesWhoseGridChangesDimensions) {
  WrongSizeSource w;
  EXPECT_TRUE(w.readGrid(0, 0));
  auto bad = w.readGrid(1, 0);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("changes dimensions"), std::string::npos) << bad.error().message;

  MemoryStepSource m("m", {test::smallZone()});
  grid::ShearedBoxParams other;
  other.dims = {5, 5, 5};
  auto refused = m.publish(0.0, {test::seriesValues(0)}, {*grid::makeShearedBox(other)});
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("changes dimensions"), std::string::npos) << refused.error().message;
  EXPECT_EQ(m.stepCount(), 0u);
  EXPECT_FALSE(m.publish(0.0, {std::vector<float>(3, 0.0f)})) << "a step of the wrong size";
}

TEST(StepSource, MemorySourcePublishesWhileOthersRead) {
  auto m = std::make_shared<MemoryStepSource>("in-situ", std::vector<grid::Zone>{test::smallZone()});
  std::thread publisher([&] {
    for (std::size_t s = 0; s < 50; ++s) ASSERT_TRUE(m->publish(double(s), {test::seriesValues(s)}));
  });
  std::size_t seen = 0;
  while (seen < 50) {
    const std::size_t n = m->stepCount();
    for (; seen < n; ++seen) {
      auto v = m->read(seen, 0);
      ASSERT_TRUE(v) << v.error().message;
      EXPECT_EQ(*v, test::seriesValues(seen));
    }
  }
  publisher.join();
  EXPECT_FALSE(m->publish(10.0, {test::seriesValues(0)})) << "times must increase";
  EXPECT_FALSE(m->movingGrid());
}

TEST(StepSource, MovingShellHasAGridPerStep) {
  MovingShellParams p;
  p.steps = 3;
  MovingShellSource src(p);
  EXPECT_TRUE(src.movingGrid());
  auto g0 = src.readGrid(0, 0), g1 = src.readGrid(1, 0);
  ASSERT_TRUE(g0 && g1);
  EXPECT_EQ(g0->dims(), g1->dims());
  EXPECT_NE(g0->coords()[0], g1->coords()[0]) << "the grid moves between steps";
  auto v = src.read(1, 0);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->size(), static_cast<std::size_t>(g1->dims().nodes()));
}

// Pieces of a zone read as their own zones: the parent's values at their nodes, the parent's
// grid cut to them, and a zone read once for all of its pieces at one step.
TEST(StepSource, PiecesAreSlicesOfTheirZone) {
  auto m = std::make_shared<MemoryStepSource>("series", std::vector<grid::Zone>{test::smallZone()});
  for (std::size_t s = 0; s < 2; ++s) ASSERT_TRUE(m->publish(double(s), {test::seriesValues(s)}));
  const grid::Dims d = m->dims(0);  // 9×7×5
  const auto halves = grid::halveRange(grid::NodeRange::whole(d), 1);
  auto src = PieceStepSource::create(m, {{0, halves[0], nullptr}, {0, halves[1], nullptr}});
  ASSERT_TRUE(src) << src.error().message;
  ASSERT_EQ((*src)->zoneCount(), 2u);
  EXPECT_EQ((*src)->dims(0).nj + (*src)->dims(1).nj, d.nj + 1) << "the cut plane is shared";
  for (std::size_t s = 0; s < 2; ++s) {
    const std::vector<float> parent = test::seriesValues(s);
    for (std::size_t k = 0; k < 2; ++k) {
      auto v = (*src)->read(s, k);
      ASSERT_TRUE(v) << v.error().message;
      const grid::NodeRange& r = halves[k];
      const grid::Dims pd = r.dims();
      ASSERT_EQ(v->size(), static_cast<std::size_t>(pd.nodes()));
      // Node (i, j, k) of the piece is node lo + (i, j, k) of the parent.
      for (std::int64_t kk = 0; kk < pd.nk; ++kk)
        for (std::int64_t j = 0; j < pd.nj; ++j)
          for (std::int64_t i = 0; i < pd.ni; ++i) {
            const std::size_t own = static_cast<std::size_t>(i + pd.ni * (j + pd.nj * kk));
            const std::size_t at =
                static_cast<std::size_t>((r.lo[0] + i) + d.ni * ((r.lo[1] + j) + d.nj * (r.lo[2] + kk)));
            ASSERT_EQ((*v)[own], parent[at]) << "piece " << k << " node " << i << "," << j << "," << kk;
          }
      auto g = (*src)->readGrid(s, k);
      ASSERT_TRUE(g) << g.error().message;
      EXPECT_EQ(g->dims(), pd);
      EXPECT_EQ(g->node(0, 0, 0), test::smallZone().node(r.lo[0], r.lo[1], r.lo[2]));
    }
  }
  EXPECT_EQ((*src)->innerReads(), 2u) << "one read of the zone per step for both pieces";

  grid::NodeRange outside = halves[1];
  outside.hi[2] = d.nk;  // one node past the zone
  auto bad = PieceStepSource::create(m, {{0, outside, nullptr}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("piece 0"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(PieceStepSource::create(m, {{1, halves[0], nullptr}})) << "zone 1 does not exist";
}

}  // namespace
}  // namespace warpvis::stream
