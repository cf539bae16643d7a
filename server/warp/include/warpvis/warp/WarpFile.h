#pragma once
// Warp files and the on-disk warp cache.
//
// A warp file is a little-endian binary: the 8-byte magic "WVWARP01", a fixed header (format
// version, the grid's content hash, resolution, method, storage, bounding box, scale/bias,
// voxel counts, the §4 error summary, payload size and FNV-1a checksum), then the payload: the
// texture (RGBA16 or RGBA32F), one class byte per voxel, and, when the error was measured, one
// float32 per voxel with the local maximum error (for the renderer's error in screen pixels). Files are written to a
// temporary name and renamed, so a reader never sees half a file; a file whose magic, version,
// sizes or checksum disagree is refused (the cache then rebuilds it).

#include <warpvis/warp/WarpError.h>

#include <filesystem>
#include <optional>

namespace warpvis::warp {

// 64-bit FNV-1a of the zone's dims and coordinate bytes: the cache key's grid part.
std::uint64_t gridHash(const grid::Zone& zone);

struct StoredWarp {
  std::uint64_t gridHash = 0;
  grid::Aabb box;
  Method method = Method::Trilinear;
  WarpTexture texture;
  std::vector<VoxelClass> cls;
  BuildStats stats;
  ErrorStats error;               // the "all points" row of measureError (samples 0: not measured)
  std::vector<float> localError;  // per voxel: the largest error near it (empty: not measured)
};

// The warp a Float32 stored warp was made from, exactly (the renderer's input): (s,t,r) from the
// texture, the classes as stored; `cell` is not stored and comes back as -1. InvalidArgument for
// Unorm16 storage, whose values are quantised.
Result<Warp> warpFromStored(const StoredWarp& stored);

StoredWarp toStored(const grid::Zone& zone, const Warp& warp, const WarpTexture& texture, const ErrorStats& error,
                    std::vector<float> localError = {});

Result<void> writeWarpFile(const std::filesystem::path& path, const StoredWarp& warp);
Result<StoredWarp> readWarpFile(const std::filesystem::path& path);

// A folder of warp files named by the hash of (grid, resolution, method, storage). get()
// returns the cached warp when a valid file matches, else builds, measures and stores it.
// With a size bound, the least recently used files go when a new one takes the folder over it
// (a hit marks its file used by setting its modification time to now: access times are not
// kept on most mounts). Several processes may share the folder: a file removed while another
// process reads it stays readable to that process (POSIX unlink).
class WarpCache {
 public:
  explicit WarpCache(std::filesystem::path folder, std::uint64_t limitBytes = 0)
      : mFolder(std::move(folder)), mLimitBytes(limitBytes) {}

  struct Lookup {
    StoredWarp warp;
    bool hit = false;         // read from the cache (no build)
    std::size_t evicted = 0;  // files removed to make room for this one
    bool waited = false;      // built by another process (a daemon sharing the folder) while this one waited
  };
  // The stored warp when its file is valid for the request, else builds, stores and returns it.
  // Several processes may share the folder: a key is built by one of them at a time (a FileLock
  // on KEY.warp.lock), the others wait for its file and read it; files appear whole (written to
  // a temporary, renamed), so a reader never sees a partial one.
  Result<Lookup> get(const grid::Zone& zone, const BuildParams& params, Storage storage,
                     const ErrorParams& error = {100'000, 1, 0}, const Progress& progress = {});

  std::filesystem::path pathFor(const grid::Zone& zone, const BuildParams& params, Storage storage) const;

  // Removes the temporary files of writes that never finished ("NAME.tmp.PID.N" whose process is
  // gone: killed mid-write), leaving those of live processes (several daemons may share the
  // folder). Returns how many went. Called when a daemon starts.
  std::size_t removeStaleTemporaries() const;

  // Removes the least recently used warp files until the folder's warp files take at most the
  // bound (none when the bound is 0); `keep` (the file just written) is never removed, even when
  // it alone is over the bound. Returns how many went.
  std::size_t evictToLimit(const std::filesystem::path& keep = {}) const;

 private:
  std::optional<StoredWarp> readValid(const std::filesystem::path& path, const grid::Zone& zone,
                                      const BuildParams& params, Storage storage) const;

  std::filesystem::path mFolder;
  std::uint64_t mLimitBytes = 0;  // 0: unbounded
};

}  // namespace warpvis::warp
