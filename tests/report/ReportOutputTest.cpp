// The report's Pareto front and its outputs' form (the measurements are the GL-side
// tool.report_quick_GLTest's job).

#include <warpvis/report/Report.h>

#include <gtest/gtest.h>

namespace warpvis::report {
namespace {

TEST(ReportTest, ParetoFrontKeepsTheNonDominatedPointsInAscendingTime) {
  //                           0    1    2    3    4    5
  const std::vector<double> x{1.0, 2.0, 3.0, 0.5, 2.5, kNaN};
  const std::vector<double> y{5.0, 2.0, 1.0, 9.0, 3.0, 0.0};
  EXPECT_EQ(paretoFront(x, y), (std::vector<std::size_t>{3, 0, 1, 2}));
  EXPECT_TRUE(paretoFront({}, {}).empty());
}

Row row(const std::string& volume, const std::string& mode, double frame, double rmse) {
  Row r;
  r.volume = volume;
  r.mode = mode;
  r.warpRes = "64x64x64";
  r.method = "trilinear";
  r.precision = "rgba16";
  r.frameSeconds = frame;
  r.rmse = rmse;
  r.psnr = 40.0;
  return r;
}

TEST(ReportTest, MarksTheFrontPerVolumeAndWritesWellFormedOutputs) {
  Report rep;
  rep.volumes = {"a", "b, with comma"};
  rep.rows = {row("a", "raycast", 0.2, 1.0), row("a", "slice", 0.4, 2.0), row("a", "raycast", 0.1, 3.0),
              row("b, with comma", "raycast", 1.0, 0.5), row("b, with comma", "resampled", kNaN, 0.1)};
  markPareto(rep.rows);
  EXPECT_TRUE(rep.rows[0].pareto);
  EXPECT_FALSE(rep.rows[1].pareto);  // slower and worse than row 0
  EXPECT_TRUE(rep.rows[2].pareto);
  EXPECT_TRUE(rep.rows[3].pareto);   // alone in its volume
  EXPECT_FALSE(rep.rows[4].pareto);  // NaN frame time

  const std::string c = csv(rep);
  EXPECT_EQ(c.rfind("volume,paper_model,", 0), 0u);
  EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), 6);
  EXPECT_NE(c.find("\"b, with comma\""), std::string::npos);
  const std::string s = svg(rep);
  EXPECT_EQ(s.rfind("<?xml", 0), 0u);
  EXPECT_NE(s.find("class=\"pareto-front\""), std::string::npos);
  EXPECT_NE(s.find("</svg>"), std::string::npos);
  const std::string m = markdown(rep);
  EXPECT_NE(m.find("## Pareto front per volume"), std::string::npos);
  EXPECT_NE(m.find("## b, with comma"), std::string::npos);
}

}  // namespace
}  // namespace warpvis::report
