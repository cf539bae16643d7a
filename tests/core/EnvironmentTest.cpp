#include <warpvis/core/Environment.h>

#include <gtest/gtest.h>

#include <cstdlib>

namespace warpvis::env {
namespace {

TEST(EnvironmentTest, DataRootPrefersTheVariable) {
  const auto saved = get("WARPVIS_DATA");
  setenv("WARPVIS_DATA", "/somewhere/else", 1);
  EXPECT_EQ(dataRoot("/fallback"), std::filesystem::path("/somewhere/else"));
  unsetenv("WARPVIS_DATA");
  EXPECT_EQ(dataRoot("/fallback"), std::filesystem::path("/fallback"));
  setenv("WARPVIS_DATA", "", 1);  // empty counts as unset
  EXPECT_EQ(dataRoot("/fallback"), std::filesystem::path("/fallback"));
  if (saved)
    setenv("WARPVIS_DATA", saved->c_str(), 1);
  else
    unsetenv("WARPVIS_DATA");
}

}  // namespace
}  // namespace warpvis::env
