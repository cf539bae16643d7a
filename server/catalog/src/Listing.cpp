#include <warpvis/catalog/Listing.h>

#include <bit>
#include <chrono>
#include <map>
#include <optional>
#include <system_error>

namespace warpvis::catalog {
namespace fs = std::filesystem;

namespace {

struct Fnv1a {
  std::uint64_t h = 14695981039346656037ull;
  void add(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      h ^= (v >> (8 * b)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
};

// What opening the entry reads: its file and the files its options name.
std::int64_t entryBytes(const Entry& e) {
  std::int64_t total = 0;
  std::error_code ec;
  const auto add = [&](const fs::path& p) {
    const auto n = fs::file_size(p, ec);
    if (!ec) total += static_cast<std::int64_t>(n);
  };
  add(e.path);
  if (e.open.q) add(*e.open.q);
  if (e.open.function) add(*e.open.function);
  for (const fs::path& p : e.open.pieces) add(p);
  return total;
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string times(const grid::Dims& d) {
  return std::to_string(d.ni) + "×" + std::to_string(d.nj) + "×" + std::to_string(d.nk);
}

}  // namespace

std::uint64_t dataFingerprint(const dataset::Dataset& data) {
  Fnv1a f;
  f.add(data.zones().size());
  for (const grid::Zone& z : data.zones()) {
    const grid::Dims& d = z.dims();
    f.add(static_cast<std::uint64_t>(d.ni));
    f.add(static_cast<std::uint64_t>(d.nj));
    f.add(static_cast<std::uint64_t>(d.nk));
    // float32: the same grid stored in single precision by one format and double by another.
    for (const glm::dvec3& p : z.coords()) {
      for (int c = 0; c < 3; ++c) f.add(std::bit_cast<std::uint32_t>(static_cast<float>(p[c])));
    }
  }
  // The first field's first step: the same grid with another solution is other data. Formats
  // name and derive fields differently (PLOT3D's Q gives ten, CGNS stores five), so the count
  // and the names are left out; the first is the density in both.
  f.add(data.steps().size());
  if (!data.fields().empty() && !data.steps().empty()) {
    for (std::size_t z = 0; z < data.zones().size(); ++z) {
      auto values = data.readScalars(0, 0, z);
      if (!values) {
        f.add(0x5ca1a2ull);  // unreadable: only its grid identifies it
        break;
      }
      for (float v : *values) f.add(std::bit_cast<std::uint32_t>(v));
    }
  }
  return f.h;
}

std::string describe(const dataset::Dataset& data) {
  const auto& zones = data.zones();
  std::string text = std::string(dataset::toString(data.format())) + " · " + plural(zones.size(), "zone", "zones");
  constexpr std::size_t kShownZones = 3;
  for (std::size_t z = 0; z < zones.size() && z < kShownZones; ++z) text += (z ? ", " : " ") + times(zones[z].dims());
  if (zones.size() > kShownZones) text += ", +" + std::to_string(zones.size() - kShownZones) + " more";
  text += " · " + plural(data.fields().size(), "field", "fields");
  constexpr std::size_t kShownFields = 4;
  for (std::size_t f = 0; f < data.fields().size() && f < kShownFields; ++f) {
    text += (f ? ", " : " (") + data.fields()[f].name;
  }
  if (data.fields().size() > kShownFields) text += ", …";
  if (!data.fields().empty()) text += ")";
  text += " · " + plural(data.steps().size(), "step", "steps");
  return text;
}

std::string withoutRoot(std::string message, const fs::path& root) {
  std::string prefix = root.generic_string();
  if (prefix.empty()) return message;
  if (prefix.back() != '/') prefix += '/';
  for (std::size_t at = message.find(prefix); at != std::string::npos; at = message.find(prefix, at)) {
    message.erase(at, prefix.size());
  }
  // The root itself, named alone.
  const std::string bare = prefix.substr(0, prefix.size() - 1);
  for (std::size_t at = message.find(bare); at != std::string::npos; at = message.find(bare, at)) {
    message.replace(at, bare.size(), "the data root");
  }
  return message;
}

Listing Listing::build(const Catalog& catalog, const ListingOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  struct Described {
    ListedDataset item;
    std::optional<std::uint64_t> data;  // opened: its fingerprint
    std::size_t fields = 0;
  };
  std::vector<Described> all;
  for (const Entry& e : catalog.entries()) {
    Described d;
    d.item.name = e.name;
    const auto prefixed = [&](std::string text) { return e.description.empty() ? text : e.description + " — " + text; };
    if (entryBytes(e) > options.maxDescribeBytes) {
      d.item.description = prefixed(std::string(dataset::toString(dataset::classifyGridFile(e.path))) +
                                    " (large: described when opened)");
    } else if (auto opened = dataset::openDataset(e.path, e.open); !opened) {
      d.item.openable = false;
      d.item.reason = withoutRoot(opened.error().message, catalog.root());
      d.item.description = prefixed("cannot be opened");
    } else {
      d.item.description = prefixed(describe(**opened));
      d.data = dataFingerprint(**opened);
      d.fields = (*opened)->fields().size();
    }
    all.push_back(std::move(d));
  }
  // The same data under several names: the one with the most fields (a format that derives
  // more, PLOT3D's Q) is listed, ties to the first by name; the others are named under it.
  std::map<std::uint64_t, std::size_t> shown;  // fingerprint -> the entry listed
  for (std::size_t n = 0; n < all.size(); ++n) {
    if (!all[n].data) continue;
    auto [it, first] = shown.emplace(*all[n].data, n);
    if (!first && all[n].fields > all[it->second].fields) it->second = n;
  }
  Listing out;
  for (std::size_t n = 0; n < all.size(); ++n) {
    Described& d = all[n];
    if (d.data && shown.at(*d.data) != n) continue;
    if (d.data) {
      for (std::size_t m = 0; m < all.size(); ++m) {
        if (m != n && all[m].data == d.data) d.item.also.push_back(all[m].item.name);
      }
    }
    out.mDatasets.push_back(std::move(d.item));
  }
  out.mSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace warpvis::catalog
