#include <warpvis/core/FileLock.h>
#include <warpvis/core/Log.h>
#include <warpvis/warp/WarpFile.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace warpvis::warp {
namespace {

namespace fs = std::filesystem;
constexpr char kMagic[8] = {'W', 'V', 'W', 'A', 'R', 'P', '0', '1'};
// Version 2: the checksum covers the header too (in version 1 a flipped bit in the box or the
// error summary went unseen). Version 1 files are refused, so the cache rebuilds them.
constexpr std::uint32_t kVersion = 2;
constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);  // the header's last field

static_assert(std::endian::native == std::endian::little, "warp files are written on little-endian hosts");

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
};

// The fixed header, written field by field (no struct padding on disk).
struct Header {
  std::uint32_t version = kVersion;
  std::uint64_t gridHash = 0;
  std::int32_t nx = 0, ny = 0, nz = 0;
  std::uint8_t method = 0, storage = 0, hasLocalError = 0;
  double box[6] = {};
  float scale[3] = {}, bias[3] = {};
  std::int64_t interior = 0, boundary = 0, exterior = 0;
  std::int64_t errorSamples = 0;
  double errorMean = 0, errorStd = 0, errorP99 = 0, errorMax = 0;
  double buildSeconds = 0;
  std::uint64_t payloadBytes = 0, checksum = 0;
};

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
bool take(const std::string& in, std::size_t& at, T& v) {
  if (in.size() - at < sizeof(T)) return false;
  std::memcpy(&v, in.data() + at, sizeof(T));
  at += sizeof(T);
  return true;
}

std::string encodeHeader(const Header& h) {
  std::string s(kMagic, sizeof kMagic);
  put(s, h.version), put(s, h.gridHash), put(s, h.nx), put(s, h.ny), put(s, h.nz), put(s, h.method), put(s, h.storage),
      put(s, h.hasLocalError);
  for (double b : h.box) put(s, b);
  for (float f : h.scale) put(s, f);
  for (float f : h.bias) put(s, f);
  put(s, h.interior), put(s, h.boundary), put(s, h.exterior), put(s, h.errorSamples);
  put(s, h.errorMean), put(s, h.errorStd), put(s, h.errorP99), put(s, h.errorMax), put(s, h.buildSeconds);
  put(s, h.payloadBytes), put(s, h.checksum);
  return s;
}

bool decodeHeader(const std::string& s, std::size_t& at, Header& h) {
  if (s.size() < sizeof kMagic || std::memcmp(s.data(), kMagic, sizeof kMagic) != 0) return false;
  at = sizeof kMagic;
  bool ok = take(s, at, h.version) && take(s, at, h.gridHash) && take(s, at, h.nx) && take(s, at, h.ny) &&
            take(s, at, h.nz) && take(s, at, h.method) && take(s, at, h.storage) && take(s, at, h.hasLocalError);
  for (double& b : h.box) ok = ok && take(s, at, b);
  for (float& f : h.scale) ok = ok && take(s, at, f);
  for (float& f : h.bias) ok = ok && take(s, at, f);
  ok = ok && take(s, at, h.interior) && take(s, at, h.boundary) && take(s, at, h.exterior) &&
       take(s, at, h.errorSamples);
  ok = ok && take(s, at, h.errorMean) && take(s, at, h.errorStd) && take(s, at, h.errorP99) &&
       take(s, at, h.errorMax) && take(s, at, h.buildSeconds);
  return ok && take(s, at, h.payloadBytes) && take(s, at, h.checksum);
}

Error bad(const fs::path& p, const std::string& what) {
  return makeError(ErrorCode::BadData, p.string() + ": " + what);
}

// The checksum starts with every header byte before the checksum field; the payload follows.
Fnv headerChecksum(const std::string& encodedHeader) {
  Fnv sum;
  sum.add(encodedHeader.data(), encodedHeader.size() - kChecksumBytes);
  return sum;
}

// What a header must hold beyond its checksum (a file written by a faulty writer, or a
// checksum that happens to agree): a real box, finite texture transform and error figures, and
// voxel classes that add up.
bool plausible(const Header& h, std::int64_t voxels) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(h.box[a]) || !std::isfinite(h.box[3 + a]) || h.box[a] > h.box[3 + a]) return false;
    if (!std::isfinite(h.scale[a]) || !std::isfinite(h.bias[a])) return false;
  }
  if (h.interior < 0 || h.boundary < 0 || h.exterior < 0 || h.interior + h.boundary + h.exterior != voxels)
    return false;
  for (double e : {h.errorMean, h.errorStd, h.errorP99, h.errorMax, h.buildSeconds})
    if (!std::isfinite(e) || e < 0) return false;
  return h.errorSamples >= 0;
}

}  // namespace

std::uint64_t gridHash(const grid::Zone& zone) {
  Fnv f;
  const grid::Dims d = zone.dims();
  f.add(&d.ni, sizeof d.ni), f.add(&d.nj, sizeof d.nj), f.add(&d.nk, sizeof d.nk);
  f.add(zone.coords().data(), zone.coords().size() * sizeof(glm::dvec3));
  return f.h;
}

StoredWarp toStored(const grid::Zone& zone, const Warp& warp, const WarpTexture& texture, const ErrorStats& error,
                    std::vector<float> localError) {
  return StoredWarp{gridHash(zone), warp.box, warp.method, texture, warp.cls, warp.stats, error, std::move(localError)};
}

Result<void> writeWarpFile(const fs::path& path, const StoredWarp& w) {
  const WarpTexture& t = w.texture;
  Header h;
  h.gridHash = w.gridHash;
  h.nx = t.res.nx, h.ny = t.res.ny, h.nz = t.res.nz;
  h.method = static_cast<std::uint8_t>(w.method);
  h.storage = static_cast<std::uint8_t>(t.storage);
  for (int a = 0; a < 3; ++a) {
    h.box[a] = w.box.lo[a];
    h.box[3 + a] = w.box.hi[a];
    h.scale[a] = t.scale[a];
    h.bias[a] = t.bias[a];
  }
  h.interior = w.stats.interior, h.boundary = w.stats.boundary, h.exterior = w.stats.exterior;
  h.errorSamples = w.error.samples;
  h.errorMean = w.error.mean, h.errorStd = w.error.stddev, h.errorP99 = w.error.p99, h.errorMax = w.error.max;
  h.buildSeconds = w.stats.seconds;
  if (!w.localError.empty() && w.localError.size() != w.cls.size()) {
    return makeError(ErrorCode::InvalidArgument, path.string() + ": local error has " +
                                                     std::to_string(w.localError.size()) + " values for " +
                                                     std::to_string(w.cls.size()) + " voxels");
  }
  h.hasLocalError = w.localError.empty() ? 0 : 1;
  const void* texels = t.storage == Storage::Unorm16 ? static_cast<const void*>(t.rgba16.data()) : t.rgba32f.data();
  const std::size_t texelBytes = t.bytes();
  const std::size_t errorBytes = w.localError.size() * sizeof(float);
  h.payloadBytes = texelBytes + w.cls.size() + errorBytes;
  Fnv sum = headerChecksum(encodeHeader(h));
  sum.add(texels, texelBytes);
  sum.add(w.cls.data(), w.cls.size());
  sum.add(w.localError.data(), errorBytes);
  h.checksum = sum.h;
  const std::string header = encodeHeader(h);

  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  // Unique per process and call, so several daemons can share one cache folder.
  static std::atomic<std::uint64_t> counter{0};
  const fs::path tmp = path.string() + ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(static_cast<const char*>(texels), static_cast<std::streamsize>(texelBytes));
    out.write(reinterpret_cast<const char*>(w.cls.data()), static_cast<std::streamsize>(w.cls.size()));
    out.write(reinterpret_cast<const char*>(w.localError.data()), static_cast<std::streamsize>(errorBytes));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return makeError(ErrorCode::Internal, tmp.string() + ": write failed");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) return makeError(ErrorCode::Internal, path.string() + ": rename failed (" + ec.message() + ")");
  return {};
}

Result<StoredWarp> readWarpFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::NotFound, path.string() + ": cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Header h;
  std::size_t at = 0;
  if (!decodeHeader(bytes, at, h)) return bad(path, "not a warp file (bad magic or short header)");
  if (h.version != kVersion)
    return bad(path, "warp file version " + std::to_string(h.version) + ", expected " + std::to_string(kVersion));
  if (h.nx < 2 || h.ny < 2 || h.nz < 2 || h.nx > 4096 || h.ny > 4096 || h.nz > 4096 || h.method > 1 || h.storage > 1 ||
      h.hasLocalError > 1) {
    return bad(path, "header holds an invalid resolution, method or storage");
  }
  StoredWarp w;
  w.gridHash = h.gridHash;
  w.method = static_cast<Method>(h.method);
  WarpTexture& t = w.texture;
  t.storage = static_cast<Storage>(h.storage);
  t.res = {h.nx, h.ny, h.nz};
  const auto voxels = static_cast<std::uint64_t>(t.res.voxels());
  const std::uint64_t texelBytes = voxels * 4 * (t.storage == Storage::Unorm16 ? 2 : 4);
  const std::uint64_t errorBytes = h.hasLocalError ? voxels * sizeof(float) : 0;
  const std::uint64_t expected = texelBytes + voxels + errorBytes;
  if (h.payloadBytes != expected || bytes.size() - at != h.payloadBytes) {
    return bad(path, "payload of " + std::to_string(bytes.size() - at) + " bytes, expected " +
                         std::to_string(expected) + " (truncated or corrupt)");
  }
  Fnv sum = headerChecksum(bytes.substr(0, at));
  sum.add(bytes.data() + at, h.payloadBytes);
  if (sum.h != h.checksum) return bad(path, "checksum mismatch (corrupt file)");
  if (!plausible(h, static_cast<std::int64_t>(voxels)))
    return bad(path, "header holds a non-finite box, transform or error, or voxel counts that do not add up");
  if (t.storage == Storage::Unorm16) {
    t.rgba16.resize(voxels * 4);
    std::memcpy(t.rgba16.data(), bytes.data() + at, texelBytes);
  } else {
    t.rgba32f.resize(voxels * 4);
    std::memcpy(t.rgba32f.data(), bytes.data() + at, texelBytes);
  }
  w.cls.resize(voxels);
  std::memcpy(w.cls.data(), bytes.data() + at + texelBytes, voxels);
  if (h.hasLocalError) {
    w.localError.resize(voxels);
    std::memcpy(w.localError.data(), bytes.data() + at + texelBytes + voxels, errorBytes);
  }
  for (int a = 0; a < 3; ++a) {
    w.box.lo[a] = h.box[a];
    w.box.hi[a] = h.box[3 + a];
    t.scale[a] = h.scale[a];
    t.bias[a] = h.bias[a];
  }
  w.stats.interior = h.interior, w.stats.boundary = h.boundary, w.stats.exterior = h.exterior;
  w.stats.seconds = h.buildSeconds;
  w.error = {h.errorSamples, h.errorMean, h.errorStd, h.errorP99, h.errorMax};
  return w;
}

fs::path WarpCache::pathFor(const grid::Zone& zone, const BuildParams& params, Storage storage) const {
  Fnv f;
  const std::uint64_t g = gridHash(zone);
  const std::uint32_t v = kVersion;
  const Resolution& r = params.resolution;
  const auto m = static_cast<std::uint8_t>(params.method), s = static_cast<std::uint8_t>(storage);
  f.add(&g, sizeof g), f.add(&v, sizeof v), f.add(&r.nx, sizeof r.nx), f.add(&r.ny, sizeof r.ny),
      f.add(&r.nz, sizeof r.nz);
  f.add(&m, 1), f.add(&s, 1);
  char name[40];
  std::snprintf(name, sizeof name, "%016llx.warp", static_cast<unsigned long long>(f.h));
  return mFolder / name;
}

Result<Warp> warpFromStored(const StoredWarp& stored) {
  if (stored.texture.storage != Storage::Float32) {
    return makeError(ErrorCode::InvalidArgument, "warpFromStored: needs Float32 storage (Unorm16 is quantised)");
  }
  Warp w;
  w.box = stored.box;
  w.res = stored.texture.res;
  w.method = stored.method;
  w.stats = stored.stats;
  w.cls = stored.cls;
  const auto n = static_cast<std::size_t>(w.res.voxels());
  if (stored.texture.rgba32f.size() != 4 * n || stored.cls.size() != n) {
    return makeError(ErrorCode::BadData, "warpFromStored: texture or classes do not match the resolution");
  }
  w.str.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    w.str[i] = {stored.texture.rgba32f[4 * i], stored.texture.rgba32f[4 * i + 1], stored.texture.rgba32f[4 * i + 2]};
  }
  w.cell.assign(n, -1);
  return w;
}

std::size_t WarpCache::removeStaleTemporaries() const {
  std::size_t removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(mFolder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto tmp = name.rfind(".tmp.");
    if (tmp == std::string::npos) continue;
    // NAME.tmp.PID.N: the writer's process id.
    const std::string rest = name.substr(tmp + 5);
    const auto dot = rest.find('.');
    if (dot == std::string::npos || dot == 0) continue;
    long long pid = 0;
    try {
      std::size_t used = 0;
      pid = std::stoll(rest.substr(0, dot), &used);
      if (used != dot) continue;
    } catch (const std::exception&) {
      continue;
    }
    if (pid <= 0 || pid > INT32_MAX) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

std::optional<StoredWarp> WarpCache::readValid(const fs::path& path, const grid::Zone& zone, const BuildParams& params,
                                               Storage storage) const {
  if (!fs::exists(path)) return std::nullopt;
  auto stored = readWarpFile(path);
  if (stored && stored->gridHash == gridHash(zone) && stored->texture.res.voxels() == params.resolution.voxels() &&
      stored->texture.res.nx == params.resolution.nx && stored->method == params.method &&
      stored->texture.storage == storage) {
    std::error_code touched;  // the LRU's "used": best effort on a read-only cache
    fs::last_write_time(path, fs::file_time_type::clock::now(), touched);
    return std::move(*stored);
  }
  log::warn("warp cache: " + (stored ? path.string() + ": does not match the request" : stored.error().message) +
            "; rebuilding");
  return std::nullopt;
}

Result<WarpCache::Lookup> WarpCache::get(const grid::Zone& zone, const BuildParams& params, Storage storage,
                                         const ErrorParams& error, const Progress& progress) {
  const fs::path path = pathFor(zone, params, storage);
  if (auto stored = readValid(path, zone, params, storage)) return Lookup{std::move(*stored), true};
  // One build per key among every process sharing the folder: the builder holds KEY.warp.lock
  // until its file is published; the others wait, then read what it wrote. A lock that cannot
  // be taken (a read-only folder) does not stop the build, only its sharing.
  std::error_code made;
  fs::create_directories(mFolder, made);
  auto lock = FileLock::acquire(path.string() + ".lock", [&] {
    log::info("warp cache: " + path.filename().string() + " is being built by another process; waiting for it");
  });
  if (!lock) log::warn("warp cache: " + lock.error().message + "; building without the lock");
  if (lock && lock->waited()) {
    if (auto stored = readValid(path, zone, params, storage)) return Lookup{std::move(*stored), true, 0, true};
  }
  auto w = buildWarp(zone, params, std::int64_t{8} << 30, progress);
  if (!w) return w.error();
  const WarpTexture texture = pack(*w, storage);
  StoredWarp stored = toStored(zone, *w, texture, ErrorStats{});
  if (error.samples > 0) {
    WarpError e = measureError(zone, *w, texture, error);
    stored.error = e.all;
    stored.localError = std::move(e.localMax);
  }
  std::size_t evicted = 0;
  if (auto ok = writeWarpFile(path, stored); !ok) {
    log::warn("warp cache: " + ok.error().message);
  } else {
    evicted = evictToLimit(path);
  }
  return Lookup{std::move(stored), false, evicted};
}

std::size_t WarpCache::evictToLimit(const fs::path& keep) const {
  if (mLimitBytes == 0) return 0;
  struct File {
    fs::path path;
    fs::file_time_type used;
    std::uint64_t bytes;
  };
  std::vector<File> files;
  std::uint64_t total = 0;
  std::error_code ec;
  for (fs::directory_iterator it(mFolder, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e1, e2;
    if (it->path().extension() != ".warp" || !it->is_regular_file(e1)) continue;
    const std::uint64_t bytes = it->file_size(e1);
    const fs::file_time_type used = it->last_write_time(e2);
    if (e1 || e2) continue;  // removed by another process meanwhile
    files.push_back({it->path(), used, bytes});
    total += bytes;
  }
  std::sort(files.begin(), files.end(),
            [](const File& a, const File& b) { return a.used != b.used ? a.used < b.used : a.path < b.path; });
  std::size_t removed = 0;
  for (const File& f : files) {
    if (total <= mLimitBytes) break;
    if (f.path == keep) continue;
    std::error_code rm;
    const bool removedHere = fs::remove(f.path, rm);
    if (rm) continue;  // not ours to remove (permissions): it still takes its room
    total -= f.bytes;  // gone, by us or by another process sharing the folder
    if (removedHere) ++removed;
  }
  if (total > mLimitBytes && !keep.empty()) {
    log::warn("warp cache: " + keep.filename().string() + " alone is over the cache bound of " +
              std::to_string(mLimitBytes >> 20) + " MiB; kept until the next warp is stored");
  }
  return removed;
}

}  // namespace warpvis::warp
