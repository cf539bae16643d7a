#include <warpvis/grid/Plot3d.h>

#include "ByteCursor.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>

namespace warpvis::grid::plot3d {
namespace {

namespace fs = std::filesystem;
using detail::ByteCursor;

enum class Kind { Grid, Solution, Function };

const char* kindName(Kind k) {
  switch (k) {
    case Kind::Grid: return "grid";
    case Kind::Solution: return "Q";
    case Kind::Function: return "function";
  }
  return "?";
}

constexpr std::int32_t kMaxBlocks = 1 << 20;
constexpr std::int32_t kMaxDim = 1 << 24;
// Nodes a file may declare over all its blocks (10^12: past any grid a file can hold), so that the
// sizes computed from a header (nodes x reals x bytes) stay far inside int64 whatever it says.
constexpr std::int64_t kMaxNodes = std::int64_t{1} << 40;

Result<std::vector<std::uint8_t>> slurp(const fs::path& path, std::int64_t maxBytes, const FileGuard& guard) {
  if (auto ok = checkFile(guard, path); !ok) return ok.error();
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::NotFound, path.string() + ": cannot read (" + ec.message() + ")");
  if (static_cast<std::int64_t>(size) > maxBytes) {
    return makeError(ErrorCode::LimitExceeded, path.string() + ": " + std::to_string(size) +
                                                   " bytes exceed the file size limit of " + std::to_string(maxBytes));
  }
  std::vector<std::uint8_t> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    return makeError(ErrorCode::BadData, path.string() + ": short read");
  }
  return bytes;
}

// ASCII PLOT3D holds only digits, signs, exponents, dots and whitespace.
bool looksAscii(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return false;
  const size_t n = std::min<size_t>(bytes.size(), 4096);
  for (size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(bytes[i]);
    const bool ok = (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.' || c == 'e' || c == 'E' || c == 'd' ||
                    c == 'D' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ',';
    if (!ok) return false;
  }
  return true;
}

bool allZero(std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes)
    if (b != 0) return false;
  return true;
}

// --- The header: block count and dims ---------------------------------------------------------

struct Header {
  std::vector<Dims> dims;
  std::vector<std::int64_t> nvar;  // function files: variables per block
  std::int64_t nq = 5;             // Q files: arrays per block (OVERFLOW may have more)
  bool overflow = false;
};

// Reads `count` int32 from a Fortran record of exactly count*4 bytes (or, for OVERFLOW Q dims,
// count*4 + 8): returns the payload length.
Result<std::int32_t> openRecord(ByteCursor& c, const std::string& what) {
  auto len = c.i32("the record marker before " + what);
  if (!len) return len.error();
  if (*len < 0 || static_cast<size_t>(*len) > c.remaining() - std::min<size_t>(c.remaining(), 4)) {
    return c.error("the record marker " + std::to_string(*len) + " before " + what + " exceeds the file");
  }
  // The closing marker must repeat the opening one.
  ByteCursor probe = c;
  probe.seek(c.offset() + static_cast<size_t>(*len));
  auto close = probe.i32("the record marker after " + what);
  if (!close) return close.error();
  if (*close != *len) {
    return probe.error("the record marker after " + what + " is " + std::to_string(*close) + ", the one before it " +
                       std::to_string(*len));
  }
  return len;
}

Result<void> closeRecord(ByteCursor& c, const std::string& what) {
  return c.skip(4, "the record marker after " + what);
}

Result<Dims> dimsFrom(const std::int32_t* v, int perBlock, ByteCursor& c, size_t block) {
  for (int a = 0; a < perBlock; ++a) {
    if (v[a] < 1 || v[a] > kMaxDim) {
      return c.error("block " + std::to_string(block) + " dimension " + std::to_string(v[a]) + " is not in 1.." +
                     std::to_string(kMaxDim));
    }
  }
  const Dims d{v[0], v[1], perBlock >= 3 ? v[2] : 1};
  if (std::int64_t{d.ni} * d.nj > kMaxNodes / d.nk) {  // the product itself could overflow
    return c.error("block " + std::to_string(block) + " dimensions " + std::to_string(d.ni) + "x" +
                   std::to_string(d.nj) + "x" + std::to_string(d.nk) + " are over " + std::to_string(kMaxNodes) +
                   " nodes");
  }
  return d;
}

// dimsPerBlock: 3 for 3D grid/Q, 2 for 2D, 4 for function files (ni, nj, nk, nvar).
Result<Header> parseHeader(ByteCursor& c, Encoding enc, bool multi, Kind kind, int dimsPerBlock) {
  Header h;
  std::int32_t blocks = 1;
  const bool fortran = enc == Encoding::Fortran;
  if (multi) {
    if (fortran) {
      auto len = openRecord(c, "the block count");
      if (!len) return len.error();
      if (*len != 4) return c.error("the block-count record holds " + std::to_string(*len) + " bytes, not 4");
    }
    auto nb = c.i32("the block count");
    if (!nb) return nb.error();
    if (*nb < 1 || *nb > kMaxBlocks)
      return c.error("block count " + std::to_string(*nb) + " is not in 1.." + std::to_string(kMaxBlocks));
    blocks = *nb;
    if (fortran)
      if (auto ok = closeRecord(c, "the block count"); !ok) return ok.error();
  }
  const size_t ints = static_cast<size_t>(blocks) * static_cast<size_t>(dimsPerBlock);
  size_t extra = 0;
  if (fortran) {
    auto len = openRecord(c, "the dimensions");
    if (!len) return len.error();
    if (static_cast<size_t>(*len) == 4 * ints + 8 && kind == Kind::Solution) {
      h.overflow = true;  // OVERFLOW: dims, then nq and nqc
      extra = 2;
    } else if (static_cast<size_t>(*len) != 4 * ints) {
      return c.error("the dimensions record holds " + std::to_string(*len) + " bytes, " + std::to_string(4 * ints) +
                     " expected for " + std::to_string(blocks) + " block(s) of " + std::to_string(dimsPerBlock) +
                     " integers");
    }
  }
  if (auto ok = c.need(4 * (ints + extra), "the dimensions"); !ok) return ok.error();
  std::vector<std::int32_t> raw(ints + extra);
  for (auto& v : raw) v = *c.i32("a dimension");
  for (size_t b = 0; b < static_cast<size_t>(blocks); ++b) {
    const std::int32_t* v = &raw[b * static_cast<size_t>(dimsPerBlock)];
    auto d = dimsFrom(v, std::min(dimsPerBlock, 3), c, b);
    if (!d) return d.error();
    h.dims.push_back(*d);
    if (dimsPerBlock == 4) {
      if (v[3] < 1 || v[3] > 4096)
        return c.error("block " + std::to_string(b) + " declares " + std::to_string(v[3]) + " function variables");
      h.nvar.push_back(v[3]);
    }
  }
  std::int64_t nodes = 0;
  for (const Dims& d : h.dims) {
    nodes += d.nodes();  // each at most kMaxNodes: no overflow before the check
    if (nodes > kMaxNodes) return c.error("the blocks declare over " + std::to_string(kMaxNodes) + " nodes");
  }
  if (h.overflow) {
    h.nq = raw[ints];
    if (h.nq < 5 || h.nq > 4096)
      return c.error("OVERFLOW header declares nq = " + std::to_string(h.nq) + " (at least 5 expected)");
  }
  if (fortran)
    if (auto ok = closeRecord(c, "the dimensions"); !ok) return ok.error();
  return h;
}

std::string candidateName(Encoding enc, bool big, bool multi) {
  return std::string(enc == Encoding::Fortran ? "Fortran" : "C") + (big ? " big-endian" : " little-endian") +
         (multi ? " multi-block" : " single-block");
}

// The (encoding, endianness, multi-block) combinations the hints allow, most common first.
struct Candidate {
  Encoding encoding;
  bool bigEndian;
  bool multiBlock;
};

std::vector<Candidate> binaryCandidates(const FormatHints& h) {
  std::vector<Candidate> out;
  for (Encoding e : {Encoding::Fortran, Encoding::CBinary}) {
    if (h.encoding && *h.encoding != e) continue;
    for (bool big : {false, true}) {
      if (h.bigEndian && *h.bigEndian != big) continue;
      for (bool multi : {true, false}) {
        if (h.multiBlock && *h.multiBlock != multi) continue;
        out.push_back({e, big, multi});
      }
    }
  }
  return out;
}

// Real sizes the hints allow.
std::vector<int> realSizes(const FormatHints& h, int preferred = 4) {
  if (h.realBytes) return {*h.realBytes};
  return preferred == 8 ? std::vector<int>{8, 4} : std::vector<int>{4, 8};
}

// --- Grid files (binary) ----------------------------------------------------------------------

Result<std::vector<Zone>> buildZones(const std::vector<Dims>& dims, std::vector<std::vector<double>>& xyz,
                                     std::vector<std::vector<std::int32_t>>& iblank, const std::string& file) {
  std::vector<Zone> zones;
  for (size_t b = 0; b < dims.size(); ++b) {
    const auto n = static_cast<size_t>(dims[b].nodes());
    std::vector<glm::dvec3> coords(n);
    const std::vector<double>& v = xyz[b];
    for (size_t i = 0; i < n; ++i) coords[i] = {v[i], v[n + i], v[2 * n + i]};
    std::optional<std::vector<std::int32_t>> ib;
    if (!iblank.empty()) ib = std::move(iblank[b]);
    auto z = Zone::create("block" + std::to_string(b), dims[b], std::move(coords), std::move(ib));
    if (!z) return makeError(z.error().code, file + ": " + z.error().message);
    zones.push_back(std::move(*z));
  }
  return zones;
}

// Which (realBytes, iblank) explain `payload` bytes for `nodes` nodes with `arrays` coordinate arrays.
std::optional<std::pair<int, bool>> explainPayload(std::int64_t payload, std::int64_t nodes, int arrays,
                                                   const FormatHints& hints) {
  for (int rb : realSizes(hints)) {
    for (bool ib : {false, true}) {
      if (hints.iblank && *hints.iblank != ib) continue;
      // payload / per == nodes, not payload == nodes * per: a header's node count can be any
      // int64 (the product overflowed: found by the reader fuzzer).
      const std::int64_t per = arrays * rb + (ib ? 4 : 0);
      if (nodes > 0 && payload % per == 0 && payload / per == nodes) return std::pair{rb, ib};
    }
  }
  return std::nullopt;
}

// Parses the structure of a binary grid file with `arrays` coordinate arrays (3, or 2 for 2D)
// and, when `read`, its values. Fails fast (before reading values) when the layout does not fit.
Result<GridFile> tryBinaryGrid(std::span<const std::uint8_t> bytes, const Candidate& cand, const FormatHints& hints,
                               const std::string& file, int arrays, bool read) {
  ByteCursor c(bytes, cand.bigEndian, file);
  auto h = parseHeader(c, cand.encoding, cand.multiBlock, Kind::Grid, arrays);
  if (!h) return h.error();
  Format f{cand.encoding, cand.bigEndian, 4, cand.multiBlock, false, false};
  std::int64_t totalNodes = 0;
  for (const Dims& d : h->dims) totalNodes += d.nodes();
  if (cand.encoding == Encoding::CBinary) {
    const auto fit = explainPayload(static_cast<std::int64_t>(c.remaining()), totalNodes, arrays, hints);
    if (!fit) {
      return c.error(std::to_string(c.remaining()) +
                     " bytes follow the header; no real size and iblank choice explains them for " +
                     std::to_string(totalNodes) + " nodes");
    }
    std::tie(f.realBytes, f.iblank) = *fit;
  } else {
    // Fortran: each block is one record; its length fixes real size and iblank.
    size_t offset = c.offset();
    for (size_t b = 0; b < h->dims.size(); ++b) {
      ByteCursor probe(bytes, cand.bigEndian, file);
      probe.seek(offset);
      auto len = openRecord(probe, "block " + std::to_string(b));
      if (!len) return len.error();
      const auto fit = explainPayload(*len, h->dims[b].nodes(), arrays, hints);
      if (!fit || (b > 0 && (fit->first != f.realBytes || fit->second != f.iblank))) {
        return probe.error("block " + std::to_string(b) + "'s record of " + std::to_string(*len) +
                           " bytes does not hold " + std::to_string(arrays) + " coordinate arrays of " +
                           std::to_string(h->dims[b].nodes()) + " nodes");
      }
      std::tie(f.realBytes, f.iblank) = *fit;
      offset = probe.offset() + static_cast<size_t>(*len) + 4;
    }
    if (offset != bytes.size()) {
      return makeError(ErrorCode::BadData,
                       file + ": " + std::to_string(bytes.size() - offset) + " bytes follow the last block");
    }
  }
  GridFile out;
  out.format = f;
  if (!read) return out;  // layout check only (used to recognise 2D files)
  std::vector<std::vector<double>> xyz(h->dims.size());
  std::vector<std::vector<std::int32_t>> iblank(f.iblank ? h->dims.size() : 0);
  for (size_t b = 0; b < h->dims.size(); ++b) {
    const std::string what = "block " + std::to_string(b) + " coordinates";
    if (cand.encoding == Encoding::Fortran)
      if (auto len = openRecord(c, what); !len) return len.error();
    const auto n = static_cast<size_t>(h->dims[b].nodes());
    xyz[b].resize(3 * n, 0.0);
    if (auto ok = c.reals(static_cast<size_t>(arrays) * n, f.realBytes, xyz[b].data(), what); !ok) return ok.error();
    if (f.iblank) {
      if (auto ok = c.need(4 * n, "block " + std::to_string(b) + " iblank"); !ok) return ok.error();
      iblank[b].resize(n);
      for (auto& v : iblank[b]) v = *c.i32("iblank");
    }
    if (cand.encoding == Encoding::Fortran)
      if (auto ok = closeRecord(c, what); !ok) return ok.error();
  }
  auto zones = buildZones(h->dims, xyz, iblank, file);
  if (!zones) return zones.error();
  out.zones = std::move(*zones);
  return out;
}

// --- ASCII ------------------------------------------------------------------------------------

Result<std::vector<double>> tokenize(std::span<const std::uint8_t> bytes, const std::string& file) {
  std::string text(bytes.begin(), bytes.end());
  for (char& ch : text) {
    if (ch == 'd' || ch == 'D') ch = 'e';  // Fortran double exponent
    if (ch == ',') ch = ' ';
  }
  std::vector<double> out;
  const char* p = text.c_str();
  const char* end = p + text.size();
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p >= end) break;
    char* next = nullptr;
    const double v = std::strtod(p, &next);
    if (next == p) {
      return makeError(ErrorCode::BadData, file + ": at byte " + std::to_string(p - text.c_str()) + ": not a number");
    }
    out.push_back(v);
    p = next;
  }
  return out;
}

// An ASCII header parsed from tokens; nullopt-style failure as an Error.
Result<Header> asciiHeader(const std::vector<double>& t, bool multi, int perBlock, size_t& pos,
                           const std::string& file) {
  auto integer = [&](size_t i, const char* what) -> Result<std::int64_t> {
    if (i >= t.size()) return makeError(ErrorCode::BadData, file + ": the file ends inside the header (" + what + ")");
    const double v = t[i];
    if (v != std::floor(v) || v < 1 || v > kMaxDim) {
      return makeError(ErrorCode::BadData, file + ": token " + std::to_string(i) + " (" + what +
                                               ") = " + std::to_string(v) + " is not a positive integer");
    }
    return static_cast<std::int64_t>(v);
  };
  Header h;
  std::int64_t blocks = 1, nodes = 0;
  pos = 0;
  if (multi) {
    auto nb = integer(pos++, "block count");
    if (!nb) return nb.error();
    blocks = *nb;
  }
  for (std::int64_t b = 0; b < blocks; ++b) {
    std::int64_t v[4] = {1, 1, 1, 1};
    for (int a = 0; a < perBlock; ++a) {
      auto d = integer(pos++, "dimension");
      if (!d) return d.error();
      v[a] = *d;
    }
    const Dims d{v[0], v[1], perBlock >= 3 ? v[2] : 1};
    // As the binary header's checks: sizes computed from the header must not overflow.
    if (d.ni * d.nj > kMaxNodes / d.nk || (nodes += d.nodes()) > kMaxNodes) {
      return makeError(ErrorCode::BadData, file + ": the blocks declare over " + std::to_string(kMaxNodes) + " nodes");
    }
    if (perBlock == 4 && v[3] > 4096) {
      return makeError(ErrorCode::BadData, file + ": block " + std::to_string(b) + " declares " + std::to_string(v[3]) +
                                               " function variables");
    }
    h.dims.push_back(d);
    if (perBlock == 4) h.nvar.push_back(v[3]);
  }
  return h;
}

Result<GridFile> tryAsciiGrid(const std::vector<double>& t, bool multi, const FormatHints& hints,
                              const std::string& file, int arrays) {
  size_t pos = 0;
  auto h = asciiHeader(t, multi, arrays, pos, file);
  if (!h) return h.error();
  std::int64_t total = 0;
  for (const Dims& d : h->dims) total += d.nodes();
  bool iblank = false;
  const auto body = static_cast<std::int64_t>(t.size() - pos);
  if (body == arrays * total && (!hints.iblank || !*hints.iblank)) {
    iblank = false;
  } else if (body == (arrays + 1) * total && (!hints.iblank || *hints.iblank)) {
    iblank = true;
  } else {
    return makeError(ErrorCode::BadData, file + ": " + std::to_string(body) + " numbers follow the header, " +
                                             std::to_string(arrays * total) + " expected for " + std::to_string(total) +
                                             " nodes");
  }
  GridFile out;
  out.format = {Encoding::Ascii, false, 8, multi, iblank, false};
  if (arrays != 3) return out;
  std::vector<std::vector<double>> xyz(h->dims.size());
  std::vector<std::vector<std::int32_t>> ib(iblank ? h->dims.size() : 0);
  for (size_t b = 0; b < h->dims.size(); ++b) {
    const auto n = static_cast<size_t>(h->dims[b].nodes());
    xyz[b].assign(t.begin() + static_cast<long>(pos), t.begin() + static_cast<long>(pos + 3 * n));
    pos += 3 * n;
    if (iblank) {
      ib[b].resize(n);
      for (size_t i = 0; i < n; ++i) {
        // A text token can be any double (-inf, 1e300): only an int32 is an iblank value
        // (casting another was undefined: found by the reader fuzzer).
        const double v = t[pos + i];
        if (!(v == std::floor(v) && v >= INT32_MIN && v <= INT32_MAX)) {
          return makeError(ErrorCode::BadData, file + ": block " + std::to_string(b) + " iblank value " +
                                                   std::to_string(v) + " (number " + std::to_string(pos + i) +
                                                   ") is not an integer");
        }
        ib[b][i] = static_cast<std::int32_t>(v);
      }
      pos += n;
    }
  }
  auto zones = buildZones(h->dims, xyz, ib, file);
  if (!zones) return zones.error();
  out.zones = std::move(*zones);
  return out;
}

// Runs `attempt` for every candidate the hints allow; exactly one must succeed.
template <class T>
Result<T> pickOne(const std::vector<std::pair<std::string, std::function<Result<T>()>>>& attempts,
                  const std::string& file, Kind kind) {
  std::vector<std::pair<std::string, T>> ok;
  std::string reasons;
  for (const auto& [name, attempt] : attempts) {
    auto r = attempt();
    if (r) {
      ok.emplace_back(name, std::move(*r));
    } else {
      reasons += "\n  as " + name + ": " + r.error().message;
    }
  }
  if (ok.size() == 1) return std::move(ok.front().second);
  if (ok.empty()) {
    return makeError(ErrorCode::BadData, file + ": not a readable PLOT3D " + std::string(kindName(kind)) +
                                             " file in any layout the hints allow:" + reasons);
  }
  std::string names;
  for (const auto& [name, unused] : ok) names += (names.empty() ? "" : " or ") + name;
  return makeError(ErrorCode::BadData, file + ": the layout is ambiguous (" + names +
                                           "); force it with the format options (encoding, endianness, multi-block)");
}

// --- Q and function files ---------------------------------------------------------------------

Result<void> checkDims(const Header& h, std::span<const Zone> grid, const std::string& file, Kind kind) {
  if (h.dims.size() != grid.size()) {
    return makeError(ErrorCode::BadData, file + ": the " + std::string(kindName(kind)) + " file has " +
                                             std::to_string(h.dims.size()) + " block(s), the grid " +
                                             std::to_string(grid.size()));
  }
  for (size_t b = 0; b < grid.size(); ++b) {
    if (h.dims[b] != grid[b].dims()) {
      return makeError(ErrorCode::BadData, file + ": block " + std::to_string(b) + " is " + h.dims[b].toString() +
                                               " but the grid's block " + std::to_string(b) + " is " +
                                               grid[b].dims().toString());
    }
  }
  return {};
}

// Trailing bytes after the last array are accepted only when all zero (the Blunt Fin Q file
// carries 484); anything else means the layout was misread.
Result<void> checkTrailing(const ByteCursor& c, std::span<const std::uint8_t> bytes) {
  if (c.remaining() == 0 || allZero(bytes.subspan(c.offset()))) return {};
  return c.error(std::to_string(c.remaining()) + " bytes after the last array are not zero padding");
}

// The real size that makes `reals` values fill `available` bytes exactly; else the first that
// fits with bytes to spare (checkTrailing then insists those are zero padding).
std::optional<int> fitRealSize(std::int64_t available, std::int64_t reals, const std::vector<int>& sizes) {
  for (int rb : sizes)
    if (reals * rb == available) return rb;
  for (int rb : sizes)
    if (reals * rb < available) return rb;
  return std::nullopt;
}

// Per-block payload: reals before the arrays (freestream), arrays, and their count per block.
Result<SolutionFile> tryBinarySolution(std::span<const std::uint8_t> bytes, const Candidate& cand,
                                       const FormatHints& hints, std::span<const Zone> grid, int preferredReal,
                                       const std::string& file) {
  ByteCursor c(bytes, cand.bigEndian, file);
  auto h = parseHeader(c, cand.encoding, cand.multiBlock, Kind::Solution, 3);
  if (!h) return h.error();
  if (auto ok = checkDims(*h, grid, file, Kind::Solution); !ok) return ok.error();
  SolutionFile out;
  out.format = {cand.encoding, cand.bigEndian, 4, cand.multiBlock, false, h->overflow};
  const bool fortran = cand.encoding == Encoding::Fortran;
  // Real size: Fortran records state it; C binary must explain the size (zero padding allowed).
  if (!fortran) {
    std::int64_t perReal = 0;
    for (const Dims& d : h->dims) perReal += 4 + 5 * d.nodes();
    auto rb = fitRealSize(static_cast<std::int64_t>(c.remaining()), perReal, realSizes(hints, preferredReal));
    if (!rb) {
      return c.error(std::to_string(c.remaining()) + " bytes follow the header; " + std::to_string(perReal) +
                     " reals (freestream + 5 arrays per block) do not fit them");
    }
    out.format.realBytes = *rb;
  }
  for (size_t b = 0; b < h->dims.size(); ++b) {
    const std::string blk = "block " + std::to_string(b);
    SolutionBlock sb;
    sb.dims = h->dims[b];
    const auto n = static_cast<size_t>(sb.dims.nodes());
    double fs[4] = {};
    if (fortran) {
      auto len = openRecord(c, blk + " freestream");
      if (!len) return len.error();
      if (!h->overflow) {
        if (*len != 16 && *len != 32)
          return c.error(blk + " freestream record holds " + std::to_string(*len) + " bytes, not 4 reals");
        out.format.realBytes = *len / 4;
      }
      // OVERFLOW's freestream record is longer (its first four reals are the standard ones);
      // its real size is fixed by the arrays' record, so peek at it first.
      ByteCursor peek = c;
      peek.seek(c.offset() + static_cast<size_t>(*len) + 4);
      auto qlen = openRecord(peek, blk + " arrays");
      if (!qlen) return qlen.error();
      const auto arrays = static_cast<size_t>(h->nq);
      if (static_cast<size_t>(*qlen) == arrays * n * 8) {
        out.format.realBytes = h->overflow ? 8 : out.format.realBytes;
      } else if (static_cast<size_t>(*qlen) == arrays * n * 4) {
        out.format.realBytes = h->overflow ? 4 : out.format.realBytes;
      }
      if (static_cast<size_t>(*qlen) != arrays * n * static_cast<size_t>(out.format.realBytes)) {
        return peek.error(blk + "'s array record holds " + std::to_string(*qlen) + " bytes, not " +
                          std::to_string(arrays) + " arrays of " + std::to_string(n) + " reals");
      }
      if (static_cast<size_t>(*len) < 4 * static_cast<size_t>(out.format.realBytes)) {
        return c.error(blk + " freestream record is too short for 4 reals");
      }
      if (auto ok = c.reals(4, out.format.realBytes, fs, blk + " freestream"); !ok) return ok.error();
      if (auto ok =
              c.skip(static_cast<size_t>(*len) - 4 * static_cast<size_t>(out.format.realBytes), blk + " freestream");
          !ok)
        return ok.error();
      if (auto ok = closeRecord(c, blk + " freestream"); !ok) return ok.error();
      if (auto l = openRecord(c, blk + " arrays"); !l) return l.error();
    } else if (auto ok = c.reals(4, out.format.realBytes, fs, blk + " freestream"); !ok) {
      return ok.error();
    }
    sb.freestream = {fs[0], fs[1], fs[2], fs[3]};
    for (size_t a = 0; a < 5; ++a) {
      sb.q[a].resize(n);
      if (auto ok = c.reals(n, out.format.realBytes, sb.q[a].data(), blk + " array " + std::to_string(a)); !ok)
        return ok.error();
    }
    if (h->nq > 5) {
      if (auto ok = c.skip(static_cast<size_t>(h->nq - 5) * n * static_cast<size_t>(out.format.realBytes),
                           blk + " extra arrays");
          !ok)
        return ok.error();
    }
    if (fortran)
      if (auto ok = closeRecord(c, blk + " arrays"); !ok) return ok.error();
    out.blocks.push_back(std::move(sb));
  }
  if (auto ok = checkTrailing(c, bytes); !ok) return ok.error();
  return out;
}

Result<FunctionFile> tryBinaryFunction(std::span<const std::uint8_t> bytes, const Candidate& cand,
                                       const FormatHints& hints, std::span<const Zone> grid, int preferredReal,
                                       const std::string& file) {
  ByteCursor c(bytes, cand.bigEndian, file);
  auto h = parseHeader(c, cand.encoding, cand.multiBlock, Kind::Function, 4);
  if (!h) return h.error();
  if (auto ok = checkDims(*h, grid, file, Kind::Function); !ok) return ok.error();
  FunctionFile out;
  out.format = {cand.encoding, cand.bigEndian, preferredReal, cand.multiBlock, false, false};
  const bool fortran = cand.encoding == Encoding::Fortran;
  std::int64_t reals = 0;
  for (size_t b = 0; b < h->dims.size(); ++b) reals += h->nvar[b] * h->dims[b].nodes();
  if (fortran) {
    ByteCursor peek = c;
    auto len = openRecord(peek, "block 0 variables");
    if (!len) return len.error();
    const std::int64_t first = h->nvar[0] * h->dims[0].nodes();
    if (*len != first * 4 && *len != first * 8) {
      return peek.error("block 0's record holds " + std::to_string(*len) + " bytes, not " + std::to_string(first) +
                        " reals");
    }
    out.format.realBytes = static_cast<int>(*len / first);
  } else {
    auto rb = fitRealSize(static_cast<std::int64_t>(c.remaining()), reals, realSizes(hints, preferredReal));
    if (!rb)
      return c.error(std::to_string(c.remaining()) + " bytes follow the header, too few for " + std::to_string(reals) +
                     " reals");
    out.format.realBytes = *rb;
  }
  for (size_t b = 0; b < h->dims.size(); ++b) {
    const std::string blk = "block " + std::to_string(b) + " variables";
    if (fortran)
      if (auto l = openRecord(c, blk); !l) return l.error();
    FunctionBlock fb;
    fb.dims = h->dims[b];
    const auto n = static_cast<size_t>(fb.dims.nodes());
    fb.variables.resize(static_cast<size_t>(h->nvar[b]));
    for (auto& v : fb.variables) {
      v.resize(n);
      if (auto ok = c.reals(n, out.format.realBytes, v.data(), blk); !ok) return ok.error();
    }
    if (fortran)
      if (auto ok = closeRecord(c, blk); !ok) return ok.error();
    out.blocks.push_back(std::move(fb));
  }
  if (auto ok = checkTrailing(c, bytes); !ok) return ok.error();
  return out;
}

Result<SolutionFile> tryAsciiSolution(const std::vector<double>& t, bool multi, std::span<const Zone> grid,
                                      const std::string& file) {
  size_t pos = 0;
  auto h = asciiHeader(t, multi, 3, pos, file);
  if (!h) return h.error();
  if (auto ok = checkDims(*h, grid, file, Kind::Solution); !ok) return ok.error();
  size_t need = pos;
  for (const Dims& d : h->dims) need += 4 + 5 * static_cast<size_t>(d.nodes());
  if (need != t.size()) {
    return makeError(ErrorCode::BadData,
                     file + ": holds " + std::to_string(t.size()) + " numbers, " + std::to_string(need) + " expected");
  }
  SolutionFile out;
  out.format = {Encoding::Ascii, false, 8, multi, false, false};
  for (const Dims& d : h->dims) {
    SolutionBlock sb;
    sb.dims = d;
    sb.freestream = {t[pos], t[pos + 1], t[pos + 2], t[pos + 3]};
    pos += 4;
    const auto n = static_cast<size_t>(d.nodes());
    for (auto& a : sb.q) {
      a.assign(t.begin() + static_cast<long>(pos), t.begin() + static_cast<long>(pos + n));
      pos += n;
    }
    out.blocks.push_back(std::move(sb));
  }
  return out;
}

std::vector<bool> multiChoices(const FormatHints& h) {
  if (h.multiBlock) return {*h.multiBlock};
  return {true, false};
}

}  // namespace

std::string Format::toString() const {
  std::string s = encoding == Encoding::Ascii     ? "ASCII"
                  : encoding == Encoding::Fortran ? "Fortran unformatted"
                                                  : "C binary";
  if (encoding != Encoding::Ascii) s += bigEndian ? ", big-endian" : ", little-endian";
  if (encoding != Encoding::Ascii) s += realBytes == 8 ? ", float64" : ", float32";
  s += multiBlock ? ", multi-block" : ", single-block";
  if (iblank) s += ", iblank";
  if (overflow) s += ", OVERFLOW Q";
  return s;
}

Result<GridFile> readGrid(const fs::path& path, const Options& options) {
  auto bytes = slurp(path, options.maxFileBytes, options.guard);
  if (!bytes) return bytes.error();
  const std::string file = path.string();
  const FormatHints& hints = options.hints;
  const bool ascii = hints.encoding ? *hints.encoding == Encoding::Ascii : looksAscii(*bytes);

  using Attempt = std::pair<std::string, std::function<Result<GridFile>()>>;
  std::vector<Attempt> attempts3d, attempts2d;
  std::vector<double> tokens;
  if (ascii) {
    auto t = tokenize(*bytes, file);
    if (!t) return t.error();
    tokens = std::move(*t);
    for (bool multi : multiChoices(hints)) {
      const std::string name = std::string("ASCII") + (multi ? " multi-block" : " single-block");
      attempts3d.push_back({name, [&, multi] { return tryAsciiGrid(tokens, multi, hints, file, 3); }});
      attempts2d.push_back({name, [&, multi] { return tryAsciiGrid(tokens, multi, hints, file, 2); }});
    }
  } else {
    for (const Candidate& cand : binaryCandidates(hints)) {
      const std::string name = candidateName(cand.encoding, cand.bigEndian, cand.multiBlock);
      attempts3d.push_back({name, [&, cand] { return tryBinaryGrid(*bytes, cand, hints, file, 3, true); }});
      attempts2d.push_back({name, [&, cand] { return tryBinaryGrid(*bytes, cand, hints, file, 2, false); }});
    }
  }
  auto grid = pickOne<GridFile>(attempts3d, file, Kind::Grid);
  if (grid && !ascii && !hints.multiBlock && grid->format.encoding == Encoding::CBinary && !grid->format.multiBlock) {
    // Without record markers, a multi-block file cut short can read as a valid single block
    // (its block count and first dims taken as ni, nj, nk). If the bytes also begin like a
    // plausible multi-block header, refuse to guess.
    ByteCursor c(*bytes, grid->format.bigEndian, file);
    if (auto h = parseHeader(c, Encoding::CBinary, true, Kind::Grid, 3); h && h->dims.size() > 1) {
      std::string dims;
      for (const Dims& d : h->dims) dims += (dims.empty() ? "" : ", ") + d.toString();
      if (dims.size() > 120) dims = dims.substr(0, 120) + ", ...";
      return makeError(ErrorCode::BadData,
                       file + ": the header reads as " + std::to_string(h->dims.size()) + " blocks (" + dims +
                           ") but the file is too short for them (truncated?); as one block it would be " +
                           grid->zones[0].dims().toString() + ". Force single-block if that is meant");
    }
  }
  if (grid && !ascii && !hints.encoding && grid->format.encoding == Encoding::CBinary) {
    // Likewise a Fortran file cut short can read as C binary. Its opening records (with
    // matching markers) give it away: real C binary data essentially never repeats a length.
    for (bool multi : {true, false}) {
      ByteCursor c(*bytes, grid->format.bigEndian, file);
      if (parseHeader(c, Encoding::Fortran, multi, Kind::Grid, 3)) {
        return makeError(ErrorCode::BadData,
                         file +
                             ": the file begins with Fortran record markers, but its records "
                             "do not add up (truncated?); read as C binary it would be a different grid. "
                             "Force the encoding if C binary is meant");
      }
    }
  }
  if (grid) return grid;
  // Before reporting the 3D failures, see whether this is a 2D grid, which deserves its own words.
  for (const auto& [name, attempt] : attempts2d) {
    if (auto g2 = attempt(); g2) {
      return makeError(ErrorCode::BadData,
                       file + ": this is a 2D PLOT3D grid (" + name + "); warpvis renders 3D volumes only");
    }
  }
  return grid.error();
}

Result<SolutionFile> readSolution(const fs::path& path, std::span<const Zone> grid, const Options& options) {
  auto bytes = slurp(path, options.maxFileBytes, options.guard);
  if (!bytes) return bytes.error();
  const std::string file = path.string();
  const FormatHints& hints = options.hints;
  const bool ascii = hints.encoding ? *hints.encoding == Encoding::Ascii : looksAscii(*bytes);
  using Attempt = std::pair<std::string, std::function<Result<SolutionFile>()>>;
  std::vector<Attempt> attempts;
  std::vector<double> tokens;
  if (ascii) {
    auto t = tokenize(*bytes, file);
    if (!t) return t.error();
    tokens = std::move(*t);
    for (bool multi : multiChoices(hints)) {
      attempts.push_back({std::string("ASCII") + (multi ? " multi-block" : " single-block"),
                          [&, multi] { return tryAsciiSolution(tokens, multi, grid, file); }});
    }
  } else {
    for (const Candidate& cand : binaryCandidates(hints)) {
      attempts.push_back({candidateName(cand.encoding, cand.bigEndian, cand.multiBlock),
                          [&, cand] { return tryBinarySolution(*bytes, cand, hints, grid, 4, file); }});
    }
  }
  return pickOne<SolutionFile>(attempts, file, Kind::Solution);
}

Result<FunctionFile> readFunction(const fs::path& path, std::span<const Zone> grid, const Options& options) {
  auto bytes = slurp(path, options.maxFileBytes, options.guard);
  if (!bytes) return bytes.error();
  const std::string file = path.string();
  if (options.hints.encoding == Encoding::Ascii || looksAscii(*bytes)) {
    return makeError(ErrorCode::BadData, file + ": ASCII function files are not supported");
  }
  using Attempt = std::pair<std::string, std::function<Result<FunctionFile>()>>;
  std::vector<Attempt> attempts;
  for (const Candidate& cand : binaryCandidates(options.hints)) {
    attempts.push_back({candidateName(cand.encoding, cand.bigEndian, cand.multiBlock),
                        [&, cand] { return tryBinaryFunction(*bytes, cand, options.hints, grid, 4, file); }});
  }
  return pickOne<FunctionFile>(attempts, file, Kind::Function);
}

}  // namespace warpvis::grid::plot3d
