#pragma once
// A fresh folder under the system temp dir, removed with everything in it on destruction.

#include <filesystem>

namespace warpvis::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return mPath; }

 private:
  std::filesystem::path mPath;
};

}  // namespace warpvis::test
