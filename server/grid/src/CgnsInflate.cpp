#include "CgnsInflate.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>
#include <zlib.h>

namespace warpvis::grid::cgns::detail {
namespace {

namespace fs = std::filesystem;

constexpr unsigned kChunkBytes = 1u << 20;

struct GzCloser {
  void operator()(gzFile_s* f) const { gzclose(f); }
};
using GzHandle = std::unique_ptr<gzFile_s, GzCloser>;

std::string errnoText(int err) {
  return std::strerror(err);
}

Result<void> writeAll(int fd, const char* data, size_t size, const std::string& where) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return makeError(ErrorCode::Internal,
                       where + ": cannot write the inflated temporary file (" + errnoText(errno) + ")");
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return {};
}

// zlib's own account of a failed gzread (corrupt data, truncated stream, I/O error).
std::string gzMessage(gzFile_s* f) {
  int code = Z_OK;
  const char* text = gzerror(f, &code);
  return text != nullptr && *text != '\0' ? text : "zlib error " + std::to_string(code);
}

}  // namespace

Result<TempFile> TempFile::create() {
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec);
  if (ec)
    return makeError(ErrorCode::Internal, "no temporary directory for inflating a CGNS file (" + ec.message() + ")");
  std::string pattern = (dir / "warpvis-cgns-XXXXXX").string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    return makeError(ErrorCode::Internal,
                     "cannot create a temporary file in " + dir.string() + " (" + errnoText(errno) + ")");
  }
  return TempFile(fs::path(name.data()), fd);
}

TempFile::TempFile(TempFile&& other) noexcept : mPath(std::move(other.mPath)), mFd(other.mFd) {
  other.mPath.clear();
  other.mFd = -1;
}

TempFile& TempFile::operator=(TempFile&& other) noexcept {
  if (this != &other) {
    release();
    mPath = std::move(other.mPath);
    mFd = other.mFd;
    other.mPath.clear();
    other.mFd = -1;
  }
  return *this;
}

TempFile::~TempFile() {
  release();
}

void TempFile::release() {
  if (mFd >= 0) ::close(mFd);
  mFd = -1;
  if (!mPath.empty()) {
    std::error_code ec;  // nothing useful to do if removal fails while unwinding
    fs::remove(mPath, ec);
  }
  mPath.clear();
}

Result<void> TempFile::close() {
  if (mFd < 0) return {};
  const int rc = ::close(mFd);
  mFd = -1;
  if (rc != 0) {
    return makeError(ErrorCode::Internal,
                     mPath.string() + ": closing the temporary file failed (" + errnoText(errno) + ")");
  }
  return {};
}

Result<TempFile> inflateToTempFile(const fs::path& gz, std::int64_t maxBytes) {
  const std::string where = gz.string();
  GzHandle in(gzopen(gz.c_str(), "rb"));
  if (!in) return makeError(ErrorCode::NotFound, where + ": cannot open (" + errnoText(errno) + ")");
  auto out = TempFile::create();
  if (!out) return out.error();

  std::vector<char> buffer(kChunkBytes);
  std::int64_t total = 0;
  for (;;) {
    const int n = gzread(in.get(), buffer.data(), kChunkBytes);
    if (n < 0) return makeError(ErrorCode::BadData, where + ": corrupt gzip data (" + gzMessage(in.get()) + ")");
    if (n == 0) break;
    total += n;
    if (total > maxBytes) {
      return makeError(ErrorCode::LimitExceeded,
                       where + ": inflates to more than the size limit of " + std::to_string(maxBytes) + " bytes");
    }
    if (auto ok = writeAll(out->fd(), buffer.data(), static_cast<size_t>(n), where); !ok) return ok.error();
  }
  // gzread returns 0 both at a clean end and when the stream stops early: only gzerror tells.
  int code = Z_OK;
  gzerror(in.get(), &code);
  if (code != Z_OK && code != Z_STREAM_END) {
    return makeError(ErrorCode::BadData, where + ": truncated or corrupt gzip data (" + gzMessage(in.get()) + ")");
  }
  if (auto ok = out->close(); !ok) return ok.error();
  return std::move(*out);
}

}  // namespace warpvis::grid::cgns::detail
