#include "SharedData.h"

#include <warpvis/core/Environment.h>

namespace warpvis::test {

std::filesystem::path sharedDataRoot() {
  return env::dataRoot(WARPVIS_DATA_DEFAULT);
}

}  // namespace warpvis::test
