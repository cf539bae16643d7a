// The catalog file (warpvis-catalog.json) a data root may hold: any text in it is an error
// naming the file and entry, or a catalog whose every entry lies inside the root.
#include <warpvis/catalog/Catalog.h>

#include "FuzzInput.h"

#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace warpvis;
  const auto& in = fuzz::folder();
  in.write(catalog::kCatalogFileName, data, size);
  auto c = catalog::Catalog::scan(in.path());
  if (c) {
    const std::string root = c->root().string() + "/";
    for (const auto& e : c->entries())
      if (e.path.string().rfind(root, 0) != 0) std::abort();  // every path inside the root
  }
  return 0;
}
