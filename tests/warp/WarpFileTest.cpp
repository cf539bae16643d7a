#include <warpvis/core/FileLock.h>
#include <warpvis/grid/Synthetic.h>
#include <warpvis/warp/WarpFile.h>

#include "TempDir.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <thread>
#include <unistd.h>

namespace warpvis::warp {
namespace {

namespace fs = std::filesystem;

struct Fixture {
  grid::Zone zone = *grid::makeShellSector({grid::Dims{12, 10, 8}});
  BuildParams params{Resolution{16, 14, 12}, Method::Trilinear, 2};
};

TEST(WarpFileTest, RoundTripsEveryField) {
  test::TempDir dir;
  Fixture f;
  auto w = buildWarp(f.zone, f.params);
  ASSERT_TRUE(w);
  for (Storage s : {Storage::Unorm16, Storage::Float32}) {
    const WarpTexture t = pack(*w, s);
    std::vector<float> local(w->str.size());
    for (std::size_t v = 0; v < local.size(); ++v) local[v] = static_cast<float>(v) * 0.5f;
    const StoredWarp stored = toStored(f.zone, *w, t, ErrorStats{10, 0.1, 0.2, 0.3, 0.4}, local);
    ASSERT_TRUE(writeWarpFile(dir.path() / "a.warp", stored));
    auto back = readWarpFile(dir.path() / "a.warp");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->gridHash, gridHash(f.zone));
    EXPECT_EQ(back->texture.rgba16, t.rgba16);
    EXPECT_EQ(back->texture.rgba32f, t.rgba32f);
    EXPECT_EQ(back->texture.scale, t.scale);
    EXPECT_EQ(back->texture.bias, t.bias);
    EXPECT_EQ(back->cls, w->cls);
    EXPECT_EQ(back->box.lo, w->box.lo);
    EXPECT_EQ(back->stats.interior, w->stats.interior);
    EXPECT_EQ(back->error.p99, 0.3);
    EXPECT_EQ(back->localError, local);
    EXPECT_FALSE(fs::exists(dir.path() / "a.warp.tmp"));
  }
}

TEST(WarpFileTest, CorruptionIsDetected) {
  test::TempDir dir;
  Fixture f;
  auto w = buildWarp(f.zone, f.params);
  ASSERT_TRUE(writeWarpFile(dir.path() / "a.warp", toStored(f.zone, *w, pack(*w, Storage::Unorm16), {})));
  std::string bytes;
  {
    std::ifstream in(dir.path() / "a.warp", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  auto writeVariant = [&](const std::string& b) {
    std::ofstream(dir.path() / "b.warp", std::ios::binary) << b;
    return readWarpFile(dir.path() / "b.warp");
  };
  std::string flipped = bytes;
  flipped[flipped.size() - 100] ^= 0x10;
  auto r1 = writeVariant(flipped);
  ASSERT_FALSE(r1);
  EXPECT_NE(r1.error().message.find("checksum mismatch"), std::string::npos);
  auto r2 = writeVariant(bytes.substr(0, bytes.size() - 1));
  ASSERT_FALSE(r2);
  EXPECT_NE(r2.error().message.find("truncated or corrupt"), std::string::npos);
  auto r3 = writeVariant("not a warp file at all");
  ASSERT_FALSE(r3);
  EXPECT_NE(r3.error().message.find("bad magic"), std::string::npos);
  for (size_t cut = 0; cut < 200; cut += 7) EXPECT_FALSE(writeVariant(bytes.substr(0, cut)));
}

TEST(WarpCacheTest, SecondRequestHitsAndACorruptFileIsRebuilt) {
  test::TempDir dir;
  Fixture f;
  WarpCache cache(dir.path());
  auto first = cache.get(f.zone, f.params, Storage::Unorm16, {5000, 1, 2});
  ASSERT_TRUE(first) << first.error().message;
  EXPECT_FALSE(first->hit);
  EXPECT_GT(first->warp.error.samples, 0);
  EXPECT_EQ(first->warp.localError.size(), first->warp.cls.size());
  auto second = cache.get(f.zone, f.params, Storage::Unorm16, {5000, 1, 2});
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->hit);
  EXPECT_EQ(second->warp.texture.rgba16, first->warp.texture.rgba16);
  EXPECT_EQ(second->warp.localError, first->warp.localError);
  // Other parameters, other file.
  BuildParams tetra = f.params;
  tetra.method = Method::Tetra;
  EXPECT_NE(cache.pathFor(f.zone, tetra, Storage::Unorm16), cache.pathFor(f.zone, f.params, Storage::Unorm16));
  EXPECT_NE(cache.pathFor(f.zone, f.params, Storage::Float32), cache.pathFor(f.zone, f.params, Storage::Unorm16));
  // Corrupt the cached file: the cache must rebuild, not use it.
  const fs::path path = cache.pathFor(f.zone, f.params, Storage::Unorm16);
  {
    std::fstream io(path, std::ios::binary | std::ios::in | std::ios::out);
    io.seekp(-50, std::ios::end);
    io.put('\x7f');
  }
  auto third = cache.get(f.zone, f.params, Storage::Unorm16, {5000, 1, 2});
  ASSERT_TRUE(third);
  EXPECT_FALSE(third->hit);
  EXPECT_EQ(third->warp.texture.rgba16, first->warp.texture.rgba16);
  EXPECT_TRUE(readWarpFile(path));  // and the rebuilt file is valid again
}

// Issue 18: the header was outside the checksum, so one flipped bit in the box made the dataset
// unusable until the file was deleted by hand, another silently halved the reported error. Now
// every single-bit flip anywhere in the header is refused, and the cache rebuilds.
TEST(WarpFileTest, AFlippedBitInTheHeaderIsDetected) {
  test::TempDir dir;
  Fixture f;
  auto w = buildWarp(f.zone, f.params);
  ASSERT_TRUE(w);
  const StoredWarp stored = toStored(f.zone, *w, pack(*w, Storage::Float32), ErrorStats{10, 0.1, 0.2, 0.3, 0.4});
  ASSERT_TRUE(writeWarpFile(dir.path() / "a.warp", stored));
  std::string bytes;
  {
    std::ifstream in(dir.path() / "a.warp", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::size_t payload = stored.texture.bytes() + stored.cls.size();
  ASSERT_GT(bytes.size(), payload);
  const std::size_t header = bytes.size() - payload;
  EXPECT_EQ(header, 195u);  // magic 8 + the fields of Header, unpadded
  int refused = 0, tried = 0;
  for (std::size_t at = 0; at < header; ++at) {
    for (int bit : {0x01, 0x20, 0x80}) {
      std::string flipped = bytes;
      flipped[at] = static_cast<char>(flipped[at] ^ bit);
      std::ofstream(dir.path() / "b.warp", std::ios::binary | std::ios::trunc) << flipped;
      ++tried;
      if (!readWarpFile(dir.path() / "b.warp")) ++refused;
    }
  }
  EXPECT_EQ(refused, tried);

  // In the cache: a flipped bit in the box (the first double after magic, version, hash,
  // resolution and the three flag bytes) rebuilds the warp with its true box.
  WarpCache cache(dir.path() / "cache");
  auto first = cache.get(f.zone, f.params, Storage::Float32, {2000, 1, 2});
  ASSERT_TRUE(first);
  const fs::path path = cache.pathFor(f.zone, f.params, Storage::Float32);
  {
    std::fstream io(path, std::ios::binary | std::ios::in | std::ios::out);
    io.seekg(8 + 4 + 8 + 12 + 3 + 6);  // a high byte of box.lo.x
    const char c = static_cast<char>(io.get());
    io.seekp(8 + 4 + 8 + 12 + 3 + 6);
    io.put(static_cast<char>(c ^ 0x04));
  }
  auto again = cache.get(f.zone, f.params, Storage::Float32, {2000, 1, 2});
  ASSERT_TRUE(again);
  EXPECT_FALSE(again->hit);
  EXPECT_EQ(again->warp.box.lo, first->warp.box.lo);
  EXPECT_EQ(again->warp.error.max, first->warp.error.max);
  EXPECT_TRUE(readWarpFile(path));
}

// Issue 18: the cache never shrank (one file per warp size, up to 352 MB each). With a bound,
// the least recently used files go when a new one takes the folder over it; a hit counts as a use.
TEST(WarpCacheTest, TheLeastRecentlyUsedWarpsGoPastTheBound) {
  test::TempDir dir;
  Fixture f;
  auto paramsOf = [&](int n) { return BuildParams{Resolution{n, n, n}, Method::Trilinear, 2}; };
  // One file's size at each resolution, to set the bound between two and three files.
  WarpCache unbounded(dir.path() / "sizes");
  std::vector<std::uint64_t> size;
  for (int n : {10, 11, 12, 13}) {
    ASSERT_TRUE(unbounded.get(f.zone, paramsOf(n), Storage::Unorm16, {0, 1, 0}));
    size.push_back(fs::file_size(unbounded.pathFor(f.zone, paramsOf(n), Storage::Unorm16)));
  }
  const std::uint64_t bound = size[0] + size[1] + size[2] + size[3] - 1;  // all four do not fit
  WarpCache cache(dir.path() / "c", bound);
  auto path = [&](int n) { return cache.pathFor(f.zone, paramsOf(n), Storage::Unorm16); };
  // Known ages, one hour apart, so the order does not hang on the clock's resolution.
  const auto now = fs::file_time_type::clock::now();
  for (int i = 0; i < 3; ++i) {
    const int n = 10 + i;
    auto got = cache.get(f.zone, paramsOf(n), Storage::Unorm16, {0, 1, 0});
    ASSERT_TRUE(got);
    EXPECT_EQ(got->evicted, 0u);
    fs::last_write_time(path(n), now - std::chrono::hours(3 - i));
  }
  // Use the oldest (10): the one used least recently is now 11.
  auto hit = cache.get(f.zone, paramsOf(10), Storage::Unorm16, {0, 1, 0});
  ASSERT_TRUE(hit);
  EXPECT_TRUE(hit->hit);
  auto fourth = cache.get(f.zone, paramsOf(13), Storage::Unorm16, {0, 1, 0});
  ASSERT_TRUE(fourth);
  EXPECT_FALSE(fourth->hit);
  EXPECT_EQ(fourth->evicted, 1u);
  EXPECT_TRUE(fs::exists(path(10)));
  EXPECT_FALSE(fs::exists(path(11)));
  EXPECT_TRUE(fs::exists(path(12)));
  EXPECT_TRUE(fs::exists(path(13)));
  // A bound lowered below what is there (a restart with a smaller --warp-cache-mb): the oldest go
  // until it holds.
  fs::last_write_time(path(10), now - std::chrono::hours(5));
  fs::last_write_time(path(12), now - std::chrono::hours(4));
  fs::last_write_time(path(13), now);
  EXPECT_EQ(WarpCache(dir.path() / "c", size[3] + 1).evictToLimit(), 2u);
  EXPECT_TRUE(fs::exists(path(13)));
  // A file alone over the bound stays while it is the one just written.
  WarpCache tiny(dir.path() / "t", 1);
  auto only = tiny.get(f.zone, paramsOf(10), Storage::Unorm16, {0, 1, 0});
  ASSERT_TRUE(only);
  EXPECT_TRUE(fs::exists(tiny.pathFor(f.zone, paramsOf(10), Storage::Unorm16)));
  EXPECT_EQ(WarpCache(dir.path() / "u").evictToLimit(), 0u);  // unbounded, absent folder
}

TEST(WarpCacheTest, AMovedGridNodeChangesTheKey) {
  Fixture f;
  std::vector<glm::dvec3> c = f.zone.coords();
  c[17].x += 1e-12;
  auto moved = grid::Zone::create("moved", f.zone.dims(), c);
  EXPECT_NE(gridHash(*moved), gridHash(f.zone));
}

}  // namespace
}  // namespace warpvis::warp

#include <warpvis/warp/WarpVti.h>

namespace warpvis::warp {
namespace {

// Reads appended array `name` back out of a .vti we wrote: finds its offset in the XML, then
// its UInt64 size header and the raw bytes after the '_' marker.
std::string vtiArray(const std::string& file, const std::string& name) {
  const std::string key = "Name=\"" + name + "\" format=\"appended\" offset=\"";
  const auto at = file.find(key);
  if (at == std::string::npos) return {};
  const std::uint64_t offset = std::stoull(file.substr(at + key.size()));
  const auto base = file.find('_', file.find("<AppendedData")) + 1;
  std::uint64_t size = 0;
  std::memcpy(&size, file.data() + base + offset, sizeof size);
  return file.substr(base + offset + sizeof size, size);
}

// kill -9 during a cache write left its temporary file forever (issue 18): the ones whose
// process is gone are removed; a live process's (another daemon sharing the folder) stay, and
// so do files that only look alike.
TEST(WarpCacheTest, UnfinishedWritesOfProcessesThatAreGoneAreRemoved) {
  test::TempDir dir;
  auto touch = [&](const std::string& name) { std::ofstream(dir.path() / name) << "x"; };
  const std::string mine = std::to_string(getpid());
  touch("a.warp.tmp.2147483646.0");  // no such process (above any pid_max)
  touch("b.warp.tmp.2147483645.7");
  touch("c.warp.tmp." + mine + ".3");  // this process: still writing
  touch("d.warp");
  touch("e.warp.tmp.notapid.1");
  touch("f.warp.tmp.12x.1");
  const WarpCache cache(dir.path());
  EXPECT_EQ(cache.removeStaleTemporaries(), 2u);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "a.warp.tmp.2147483646.0"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "b.warp.tmp.2147483645.7"));
  for (const std::string& kept : {"c.warp.tmp." + mine + ".3", std::string("d.warp"),
                                  std::string("e.warp.tmp.notapid.1"), std::string("f.warp.tmp.12x.1")}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / kept)) << kept;
  }
  EXPECT_EQ(WarpCache(dir.path() / "absent").removeStaleTemporaries(), 0u);
}

// Issue 19: daemons sharing one cache folder build a key once. Two caches asking at once (each
// as a process would, with its own lock) give one build and one read of what it wrote, in
// whichever order they run.
TEST(WarpCacheTest, TwoCachesAskingForOneKeyAtOnceBuildItOnce) {
  test::TempDir dir;
  Fixture f;
  std::optional<Result<WarpCache::Lookup>> a, b;
  std::thread ta([&] { a = WarpCache(dir.path()).get(f.zone, f.params, Storage::Float32, {2000, 1, 2}); });
  std::thread tb([&] { b = WarpCache(dir.path()).get(f.zone, f.params, Storage::Float32, {2000, 1, 2}); });
  ta.join();
  tb.join();
  ASSERT_TRUE(*a && *b);
  EXPECT_EQ(int((*a)->hit) + int((*b)->hit), 1) << "built " << 2 - int((*a)->hit) - int((*b)->hit) << " times";
  EXPECT_EQ((*a)->warp.texture.rgba32f, (*b)->warp.texture.rgba32f);
  EXPECT_FALSE(fs::exists(WarpCache(dir.path()).pathFor(f.zone, f.params, Storage::Float32).string() + ".lock"));
}

// While another process holds the key's lock, the cache does not build: it reads the file that
// process publishes. A lock file its killed builder left (no holder) blocks nothing.
TEST(WarpCacheTest, AKeyBeingBuiltElsewhereIsWaitedForAndAStaleLockFileIsNot) {
  test::TempDir dir;
  Fixture f;
  WarpCache cache(dir.path());
  const fs::path path = cache.pathFor(f.zone, f.params, Storage::Float32);
  const fs::path lockPath = path.string() + ".lock";
  {
    auto taken = FileLock::acquire(lockPath);  // "another daemon" builds the key
    ASSERT_TRUE(taken);
    std::optional<FileLock> other(std::move(*taken));
    std::optional<Result<WarpCache::Lookup>> got;
    std::thread asker([&] { got = cache.get(f.zone, f.params, Storage::Float32, {2000, 1, 2}); });
    auto w = buildWarp(f.zone, f.params);
    ASSERT_TRUE(w);
    StoredWarp stored = toStored(f.zone, *w, pack(*w, Storage::Float32), ErrorStats{7, 0.5, 0.1, 0.9, 1.25});
    ASSERT_TRUE(writeWarpFile(path, stored));
    other.reset();  // published, then lets go
    asker.join();
    ASSERT_TRUE(*got) << (*got).error().message;
    EXPECT_TRUE((*got)->hit);
    EXPECT_EQ((*got)->warp.error.max, 1.25);  // what the other one wrote, not a build of its own
  }
  // A stale lock file, as a builder killed with -9 leaves it.
  fs::remove(path);
  std::ofstream(lockPath) << "";
  auto rebuilt = cache.get(f.zone, f.params, Storage::Float32, {2000, 1, 2});
  ASSERT_TRUE(rebuilt);
  EXPECT_FALSE(rebuilt->hit);
  EXPECT_FALSE(fs::exists(lockPath));
}

TEST(WarpVtiTest, ImageDataHoldsTheLatticeAndTheDecodedValues) {
  test::TempDir dir;
  Fixture f;
  auto w = buildWarp(f.zone, f.params);
  ASSERT_TRUE(w);
  const WarpTexture t = pack(*w, Storage::Unorm16);
  const WarpError e = measureError(f.zone, *w, t, {2000, 1, 2});
  ASSERT_TRUE(writeVti(dir.path() / "w.vti", *w, t, &e.localMax));
  std::ifstream in(dir.path() / "w.vti", std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(file.find("WholeExtent=\"0 15 0 13 0 11\""), std::string::npos);
  const std::string s = vtiArray(file, "s"), cls = vtiArray(file, "class"), err = vtiArray(file, "localError");
  ASSERT_EQ(s.size(), w->str.size() * 4);
  ASSERT_EQ(cls.size(), w->str.size());
  ASSERT_EQ(err.size(), w->str.size() * 4);
  for (std::size_t v = 0; v < w->str.size(); v += 13) {
    float sv;
    std::memcpy(&sv, s.data() + 4 * v, 4);
    EXPECT_EQ(sv, static_cast<float>(t.decode(v).x)) << v;
    EXPECT_EQ(static_cast<std::uint8_t>(cls[v]), static_cast<std::uint8_t>(w->cls[v]));
  }
  EXPECT_TRUE(file.size() > 8 && file.compare(file.size() - 11, 11, "</VTKFile>\n") == 0);
  const std::vector<float> wrong(3);
  EXPECT_FALSE(writeVti(dir.path() / "x.vti", *w, t, &wrong));
}

}  // namespace
}  // namespace warpvis::warp
