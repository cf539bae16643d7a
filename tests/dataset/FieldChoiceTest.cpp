// The field and display range a dataset opens with (pipeline/FieldChoice.h, render/
// DefaultScene.h), on the real datasets: the LOx post's density is 1 everywhere, so it opens on
// momentum-x with the density named; the Blunt Fin and the delta wing open on density with
// their free stream made transparent; a requested field is summarised as it is.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/pipeline/FieldChoice.h>

#include "SharedData.h"

#include <gtest/gtest.h>

namespace warpvis::pipeline {
namespace {

std::unique_ptr<dataset::Dataset> openPlot3d(const std::filesystem::path& xyz, const std::filesystem::path& q) {
  dataset::OpenOptions o;
  o.q = q.string();
  auto ds = dataset::openDataset(xyz.string(), o);
  EXPECT_TRUE(ds) << ds.error().message;
  return ds ? std::move(*ds) : nullptr;
}

TEST(FieldChoiceRealDataTest, LoxPostPassesOverItsConstantDensity) {
  WARPVIS_SHARED_DATA(xyz, "lox-post/postxyz.bin");
  WARPVIS_SHARED_DATA(q, "lox-post/postq.bin");
  auto ds = openPlot3d(xyz, q);
  ASSERT_TRUE(ds);
  auto c = chooseField(*ds, 0, {});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(ds->fields()[c->field].name, "momentum-x");
  EXPECT_EQ(c->constantFields, (std::vector<std::string>{"density"}));
  ASSERT_FALSE(c->notes.empty());
  EXPECT_NE(c->notes[0].find("'density' (1) is constant at step 0"), std::string::npos) << c->notes[0];
  EXPECT_NE(c->notes[0].find("showing 'momentum-x'"), std::string::npos) << c->notes[0];
  EXPECT_FALSE(c->summary.constant());
  // The range is inside the extremes and leaves a few outliers out (the README's -0.215 .. 1.36).
  EXPECT_NEAR(c->summary.min, -0.215009, 1e-5);
  EXPECT_NEAR(c->summary.max, 1.36175, 1e-5);
  EXPECT_GT(c->summary.range.lo, c->summary.min);
  EXPECT_LT(c->summary.range.hi, c->summary.max);
  EXPECT_GT(c->summary.below + c->summary.above, 0);

  // Asked for, the density is summarised as it is: constant, with a note.
  auto density = chooseField(*ds, 0, {}, *ds->fieldIndex("density"));
  ASSERT_TRUE(density);
  EXPECT_TRUE(density->summary.constant());
  ASSERT_EQ(density->notes.size(), 1u);
  EXPECT_NE(density->notes[0].find("is constant (1)"), std::string::npos) << density->notes[0];
}

TEST(FieldChoiceRealDataTest, BluntFinAndDeltaWingHideTheirFreeStream) {
  for (const auto& [xyzRel, qRel] : {std::pair{"blunt-fin/bluntfinxyz.bin", "blunt-fin/bluntfinq.bin"},
                                     std::pair{"delta-wing/plot3d/deltaxyz.bin", "delta-wing/plot3d/deltaq.bin"}}) {
    WARPVIS_SHARED_DATA(xyz, xyzRel);
    WARPVIS_SHARED_DATA(q, qRel);
    auto ds = openPlot3d(xyz, q);
    ASSERT_TRUE(ds);
    auto c = chooseField(*ds, 0, {});
    ASSERT_TRUE(c) << c.error().message;
    EXPECT_EQ(ds->fields()[c->field].name, "density") << xyzRel;
    EXPECT_TRUE(c->notes.empty()) << xyzRel;
    // Density normalised by the free stream's: the background that fills the volume is 1.
    EXPECT_TRUE(c->summary.dominated()) << xyzRel << ": " << c->summary.modeShare;
    EXPECT_NEAR(c->summary.mode, 1.0, c->summary.modeWidth) << xyzRel;
    auto tf = render::defaultTransfer(c->summary);
    ASSERT_TRUE(tf);
    EXPECT_EQ(render::evaluate(*tf, c->summary.mode).a, 0.0) << xyzRel;
  }
}

}  // namespace
}  // namespace warpvis::pipeline
