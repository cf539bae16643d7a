#pragma once
// The datasets a daemon serves, each under a unique URL-safe name, found once at start-up under
// a data root. Clients only ever send names; a name becomes a path here and nowhere else, and
// every path handed out lies inside the canonical root (docs/catalog.md).
//
// Discovery (Catalog::scan): when the root holds `warpvis-catalog.json`, that file alone says
// what is served (see docs/catalog.md for its keys). Otherwise files are listed by extension, as
// dataset::classifyGridFile reads them:
//   .json      only warpvis-raw descriptors (an object whose "format" is "warpvis-raw"; files
//              above 1 MiB and any file named warpvis-catalog.json are skipped unread)
//   .p3d       VTK PLOT3D descriptors that grid::plot3d::readMeta accepts (files present, 3D)
//   .vts .pvd .vtm .cgns .cgns.gz (numbered pieces NAME_0.vts, NAME_1.vts, … in one folder are
//              one entry NAME, its zones in number order)
//   PLOT3D grids `S.xyz`, `S.x`, `S.g`, `Sxyz.bin` with a Q file beside them (`S.q`, `Sq.bin`);
//              a function file `S.f` / `Sf.bin` is attached when present. Grids without a Q
//              file are not listed: those extensions are too common to guess on.
// A .vts named by a .pvd or .vtm that is listed is a piece of it and is not listed on its own.
// Names: the path relative to the root, '/'-separated, without the extension (for PLOT3D pairs
// without the "xyz" marker either: blunt-fin/bluntfinxyz.bin is "blunt-fin/bluntfin"). Where two
// files would share a name, each keeps its full relative path with extension instead. Files and
// folders whose names use characters outside [A-Za-z0-9._~-], hidden ones (".x") and symlinks
// that resolve outside the root are skipped, with a note.
//
// A Catalog is immutable after construction, so any number of threads may read it.

#include <warpvis/core/Result.h>
#include <warpvis/dataset/Dataset.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace warpvis::catalog {

inline constexpr const char* kCatalogFileName = "warpvis-catalog.json";

struct Entry {
  std::string name;             // unique, URL-safe ("blunt-fin/bluntfin", "delta-wing/plot3d/delta")
  std::filesystem::path path;   // absolute, canonical, inside the root
  dataset::OpenOptions open;    // q / function files of a bare PLOT3D grid (canonical, inside the root)
  std::string description;      // from the catalog file; empty when discovered
  nlohmann::json defaultScene;  // null or an object (the daemon interprets it)
};

struct CatalogOptions {
  std::size_t maxEntries = 1000;  // scan stops there (with a note); a catalog file with more is refused
  int maxDepth = 4;               // folder levels below the root that are searched (files in the root: 0)
  // Whether an entry opens is Listing's to find out (Listing.h): the scan only names files.
};

class Catalog {
 public:
  // Discovers the datasets under `root` (a folder; NotFound otherwise). A catalog file that is
  // not valid (bad JSON, unknown key, duplicate name, missing file, path outside the root) is an
  // error naming the file and the entry, not a partial catalog.
  static Result<Catalog> scan(const std::filesystem::path& root, const CatalogOptions& options = {});

  // A single dataset file served as the only entry (warpvisd --dataset FILE); its folder is the
  // root. `name` defaults to the file's name as scan would derive it; a bare PLOT3D grid gets
  // the Q / function file beside it when there is one.
  static Result<Catalog> single(const std::filesystem::path& file, std::string name = {});

  const std::vector<Entry>& entries() const { return mEntries; }  // sorted by name
  const std::filesystem::path& root() const { return mRoot; }     // canonical
  // What discovery skipped and why, for the daemon's log.
  const std::vector<std::string>& notes() const { return mNotes; }

  // The check for every file an opened dataset names (OpenOptions::guard): it must still lie
  // inside the root when it is read (InvalidArgument naming only its file name otherwise; NotFound
  // when it is gone).
  grid::FileGuard guard() const;

  // The entry called `name`. InvalidArgument (before any lookup) for names that are empty or
  // hold "..", a leading '/', a backslash, NUL or another control character; NotFound listing
  // up to 10 of the available names otherwise.
  Result<const Entry*> find(std::string_view name) const;

 private:
  Catalog() = default;
  void index();

  std::filesystem::path mRoot;
  std::vector<Entry> mEntries;
  std::vector<std::string> mNotes;
  std::map<std::string, std::size_t, std::less<>> mByName;
};

// Whether `name` may name an entry: non-empty '/'-separated components of [A-Za-z0-9._~-], none
// "." or "..". InvalidArgument saying what is wrong otherwise.
Result<void> checkName(std::string_view name);

// The security check used everywhere a client-supplied name becomes a path: `relative` must be a
// relative path without NUL or control characters, and the canonical form of root/relative
// (symlinks of its existing part resolved, "." and ".." folded) must lie inside the canonical
// root. The path need not exist. InvalidArgument when it escapes; NotFound when root does not
// exist. Files can change after the check: callers open the returned path at once.
Result<std::filesystem::path> resolveInsideRoot(const std::filesystem::path& root, std::string_view relative);

}  // namespace warpvis::catalog
