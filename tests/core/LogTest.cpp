#include <warpvis/core/Log.h>

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

namespace warpvis::log {
namespace {

// Installs a capturing sink and a level for one test, restoring both afterwards.
class LogCapture {
 public:
  explicit LogCapture(Level l) : mOldLevel(level()) {
    setLevel(l);
    mOldSink = setSink([this](Level lv, std::string_view m) { lines.emplace_back(lv, std::string(m)); });
  }
  ~LogCapture() {
    setSink(mOldSink);
    setLevel(mOldLevel);
  }
  std::vector<std::pair<Level, std::string>> lines;

 private:
  Level mOldLevel;
  Sink mOldSink;
};

TEST(LogTest, ParsesEveryLevelName) {
  for (Level l : {Level::Trace, Level::Debug, Level::Info, Level::Warn, Level::Error, Level::Off}) {
    Level parsed = Level::Info;
    ASSERT_TRUE(parseLevel(toString(l), parsed)) << toString(l);
    EXPECT_EQ(parsed, l);
  }
  Level untouched = Level::Warn;
  EXPECT_FALSE(parseLevel("verbose", untouched));
  EXPECT_EQ(untouched, Level::Warn);
}

TEST(LogTest, FiltersBelowTheLevel) {
  LogCapture capture(Level::Warn);
  info("hidden");
  warn("shown");
  error("also shown");
  ASSERT_EQ(capture.lines.size(), 2u);
  EXPECT_EQ(capture.lines[0].first, Level::Warn);
  EXPECT_EQ(capture.lines[0].second, "shown");
  EXPECT_EQ(capture.lines[1].second, "also shown");
}

TEST(LogTest, OffSilencesEverything) {
  LogCapture capture(Level::Off);
  error("nothing");
  EXPECT_TRUE(capture.lines.empty());
}

TEST(LogTest, ConcurrentWritersLoseNoLine) {
  LogCapture capture(Level::Info);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([] {
      for (int i = 0; i < 250; ++i) info("line");
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(capture.lines.size(), 1000u);
}

}  // namespace
}  // namespace warpvis::log
