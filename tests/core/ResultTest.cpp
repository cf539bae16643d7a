#include <warpvis/core/Result.h>

#include <gtest/gtest.h>

#include <memory>

namespace warpvis {
namespace {

Result<int> parsePositive(int v) {
  if (v <= 0) return makeError(ErrorCode::InvalidArgument, "value " + std::to_string(v) + " is not positive");
  return v;
}

TEST(ResultTest, HoldsValueOrError) {
  const Result<int> ok = parsePositive(7);
  ASSERT_TRUE(ok.hasValue());
  EXPECT_EQ(*ok, 7);

  const Result<int> bad = parsePositive(-2);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::InvalidArgument);
  EXPECT_EQ(bad.error().message, "value -2 is not positive");
}

TEST(ResultTest, MovesMoveOnlyValuesOut) {
  Result<std::unique_ptr<int>> r = std::make_unique<int>(42);
  std::unique_ptr<int> p = std::move(r).value();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(*p, 42);
}

TEST(ResultTest, VoidResultReportsFailure) {
  const Result<void> ok;
  EXPECT_TRUE(ok.hasValue());
  const Result<void> bad = makeError(ErrorCode::BadData, "truncated");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "truncated");
  EXPECT_STREQ(toString(bad.error().code), "bad data");
}

}  // namespace
}  // namespace warpvis
