#pragma once
// What a client sees of the catalog (list_datasets): each entry opened once when the daemon
// starts, described in a line (format, zones and their dims, fields, steps), the same data under
// another format listed once (the name with the most fields; the others named under it), and
// files that can never open listed as such with the reason, without a server path.

#include <warpvis/catalog/Catalog.h>

#include <cstdint>
#include <string>
#include <vector>

namespace warpvis::catalog {

struct ListedDataset {
  std::string name;
  std::string description;  // "PLOT3D · 1 zone 40×32×32 · 5 fields · 1 step"; the catalog file's when it has one
  std::vector<std::string> also;  // names of the same data in other formats (they still open)
  bool openable = true;
  std::string reason;  // !openable: why, with paths relative to the data root
};

struct ListingOptions {
  // Entries larger than this (all their files) are not opened to be described: listed with what
  // their name tells, opened only when a client asks.
  std::int64_t maxDescribeBytes = std::int64_t{4} << 30;
};

class Listing {
 public:
  // Opens every entry of `catalog` (grids and metadata; no scalars beyond what the readers read
  // on open) and builds the list. Never fails: an entry that does not open is listed as such.
  static Listing build(const Catalog& catalog, const ListingOptions& options = {});

  const std::vector<ListedDataset>& datasets() const { return mDatasets; }
  double seconds() const { return mSeconds; }  // what building it took

 private:
  std::vector<ListedDataset> mDatasets;
  double mSeconds = 0.0;
};

// A fingerprint of a dataset's data that does not depend on its file format: zone dims, node
// coordinates rounded to float32, the step count and the first field's values at the first step
// (float32). Equal fingerprints: the same data (field names and derived fields may differ).
std::uint64_t dataFingerprint(const dataset::Dataset& data);

// The one-line description of an opened dataset.
std::string describe(const dataset::Dataset& data);

// `message` with every occurrence of the root's path (canonical, with its trailing '/') removed,
// so a reason names files as the catalog does, relative to the data root.
std::string withoutRoot(std::string message, const std::filesystem::path& root);

}  // namespace warpvis::catalog
