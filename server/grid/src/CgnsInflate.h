#pragma once
// Private to the CGNS reader: libcgns opens files by name only, so a gzip-compressed CGNS file
// is inflated to a private temporary file first.

#include <warpvis/core/Result.h>

#include <cstdint>
#include <filesystem>

namespace warpvis::grid::cgns::detail {

// A file created with mkstemp under the system temp dir (so no other process can race us to
// its name), removed when the object dies: also when the read that needed it fails.
class TempFile {
 public:
  static Result<TempFile> create();
  TempFile(TempFile&& other) noexcept;
  TempFile& operator=(TempFile&& other) noexcept;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile();

  const std::filesystem::path& path() const { return mPath; }
  int fd() const { return mFd; }
  // Closes the descriptor (the file stays until destruction); reports a failed flush.
  Result<void> close();

 private:
  TempFile(std::filesystem::path path, int fd) : mPath(std::move(path)), mFd(fd) {}
  void release();
  std::filesystem::path mPath;
  int mFd = -1;
};

// Inflates `gz` into a new TempFile. Stops with LimitExceeded as soon as the inflated size
// passes `maxBytes` (never a partial file), with BadData on corrupt or truncated gzip data.
Result<TempFile> inflateToTempFile(const std::filesystem::path& gz, std::int64_t maxBytes);

}  // namespace warpvis::grid::cgns::detail
