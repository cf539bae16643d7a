#include "TempDir.h"

#include <cstdlib>
#include <string>

namespace warpvis::test {

TempDir::TempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "warpvis-test-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw std::filesystem::filesystem_error("mkdtemp failed", std::error_code(errno, std::generic_category()));
  mPath = pattern;
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(mPath, ignored);
}

}  // namespace warpvis::test
