#pragma once
// The real datasets of ../shared/data (or $WARPVIS_DATA): never copied into the repository.
// Tests that need one skip with a message naming the folder when it is absent.

#include <gtest/gtest.h>

#include <filesystem>

namespace warpvis::test {

std::filesystem::path sharedDataRoot();

}  // namespace warpvis::test

// Declares `const std::filesystem::path var` = the data file `rel`, or skips the test.
#define WARPVIS_SHARED_DATA(var, rel)                                                                        \
  const std::filesystem::path var = ::warpvis::test::sharedDataRoot() / (rel);                               \
  if (!std::filesystem::exists(var)) {                                                                       \
    GTEST_SKIP() << "real dataset " << var << " is absent (set WARPVIS_DATA to the folder of the datasets)"; \
  }
