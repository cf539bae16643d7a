#pragma once
// What the reader fuzz targets share: the readers take paths, so each input is written to a file
// of a per-process folder (under $TMPDIR, removed at exit) with the extension the reader expects.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace warpvis::fuzz {

class InputFolder {
 public:
  InputFolder() {
    std::error_code ec;
    mPath = std::filesystem::temp_directory_path(ec) / ("warpvis-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(mPath, ec);
  }
  ~InputFolder() {
    std::error_code ec;
    std::filesystem::remove_all(mPath, ec);
  }
  // Writes `size` bytes to NAME in the folder and returns its path.
  std::filesystem::path write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::filesystem::path p = mPath / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return p;
  }
  const std::filesystem::path& path() const { return mPath; }

 private:
  std::filesystem::path mPath;
};

// One folder for the whole run (libFuzzer calls the target millions of times in one process).
inline const InputFolder& folder() {
  static const InputFolder f;
  return f;
}

}  // namespace warpvis::fuzz
