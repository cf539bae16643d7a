// VTK XML readers: the real combustor pieces of ../shared/data checked node by node against the
// PLOT3D combustor they were sub-sampled from, files this test writes in every encoding read back
// bit for bit, and malformed files (truncated, lying headers, corrupt zlib…) refused by name.

#include <warpvis/grid/Plot3d.h>
#include <warpvis/grid/Vtk.h>

#include "SharedData.h"
#include "TempDir.h"

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <zlib.h>

namespace warpvis::grid::vtk {
namespace {

namespace fs = std::filesystem;

// --- A small VTK XML writer, only for these tests ------------------------------------------------

enum class Format { Ascii, Binary, AppendedRaw, AppendedBase64 };

struct Layout {
  Format format = Format::Binary;
  bool zlib = false;
  bool uint64Header = false;
  bool bigEndian = false;
  std::size_t blockSize = 64;  // small, so every array spans several compressed blocks
  bool jointBase64 = false;    // header and data as one base64 run (VTK writes two)
  bool wrapBase64 = false;     // a newline every 76 characters of inline base64
};

struct Array {
  std::string name;
  std::string type = "Float32";
  int components = 1;
  std::vector<double> values;
  std::optional<std::string> payload;  // replaces the header + data bytes, to write lying headers
};

struct Piece {
  std::array<int, 6> extent{0, 0, 0, 0, 0, 0};
  Array points;
  std::vector<Array> pointData;
};

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t bits = 0;
    for (std::size_t b = 0; b < 3; ++b) {
      bits = (bits << 8) | (b < n ? static_cast<unsigned char>(bytes[i + b]) : 0u);
    }
    for (std::size_t c = 0; c < 4; ++c) {
      out += c <= n ? kAlphabet[(bits >> (18 - 6 * c)) & 63] : '=';
    }
  }
  return out;
}

template <class T>
void appendValue(std::string& out, T value, bool bigEndian) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string valueBytes(const Array& a, bool bigEndian) {
  std::string out;
  for (double v : a.values) {
    if (a.type == "Float32") appendValue(out, static_cast<float>(v), bigEndian);
    if (a.type == "Float64") appendValue(out, v, bigEndian);
    if (a.type == "Int8") appendValue(out, static_cast<std::int8_t>(v), bigEndian);
    if (a.type == "UInt8") appendValue(out, static_cast<std::uint8_t>(v), bigEndian);
    if (a.type == "Int16") appendValue(out, static_cast<std::int16_t>(v), bigEndian);
    if (a.type == "UInt16") appendValue(out, static_cast<std::uint16_t>(v), bigEndian);
    if (a.type == "Int32") appendValue(out, static_cast<std::int32_t>(v), bigEndian);
    if (a.type == "UInt32") appendValue(out, static_cast<std::uint32_t>(v), bigEndian);
    if (a.type == "Int64") appendValue(out, static_cast<std::int64_t>(v), bigEndian);
    if (a.type == "UInt64") appendValue(out, static_cast<std::uint64_t>(v), bigEndian);
  }
  return out;
}

std::string headerInt(std::uint64_t v, const Layout& layout) {
  std::string out;
  if (layout.uint64Header) {
    appendValue(out, v, layout.bigEndian);
  } else {
    appendValue(out, static_cast<std::uint32_t>(v), layout.bigEndian);
  }
  return out;
}

struct Payload {
  std::string header, body;
};

Payload payload(const Array& a, const Layout& layout) {
  if (a.payload) return {"", *a.payload};
  const std::string data = valueBytes(a, layout.bigEndian);
  if (!layout.zlib) return {headerInt(data.size(), layout), data};
  Payload p;
  const std::size_t blocks = (data.size() + layout.blockSize - 1) / layout.blockSize;
  std::vector<std::string> packed;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t n = std::min(layout.blockSize, data.size() - b * layout.blockSize);
    std::string out(compressBound(n), '\0');
    uLongf size = out.size();
    EXPECT_EQ(compress(reinterpret_cast<Bytef*>(out.data()), &size,
                       reinterpret_cast<const Bytef*>(data.data() + b * layout.blockSize), n),
              Z_OK);
    out.resize(size);
    packed.push_back(out);
  }
  p.header = headerInt(blocks, layout) + headerInt(layout.blockSize, layout) +
             headerInt(data.size() % layout.blockSize, layout);
  for (const auto& block : packed) {
    p.header += headerInt(block.size(), layout);
    p.body += block;
  }
  return p;
}

std::string encode64(const Payload& p, const Layout& layout) {
  return layout.jointBase64 ? base64(p.header + p.body) : base64(p.header) + base64(p.body);
}

std::string wrap(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); i += 76) out += "\n        " + text.substr(i, 76);
  return out + "\n      ";
}

std::string asciiValues(const std::vector<double>& values) {
  std::string out;
  for (double v : values) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
    out.append(buf, r.ptr) += ' ';
  }
  return out;
}

std::string extentText(const std::array<int, 6>& e) {
  std::string out;
  for (int v : e) out += std::to_string(v) + " ";
  out.pop_back();
  return out;
}

std::string dataArray(const Array& a, const Layout& layout, std::string& appended) {
  std::string head = "<DataArray type=\"" + a.type + "\" Name=\"" + a.name + "\" NumberOfComponents=\"" +
                     std::to_string(a.components) + "\"";
  switch (layout.format) {
    case Format::Ascii: return head + " format=\"ascii\">" + asciiValues(a.values) + "</DataArray>\n";
    case Format::Binary: {
      std::string text = encode64(payload(a, layout), layout);
      if (layout.wrapBase64) text = wrap(text);
      return head + " format=\"binary\">" + text + "</DataArray>\n";
    }
    case Format::AppendedRaw:
    case Format::AppendedBase64: {
      head += " format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\"/>\n";
      const Payload p = payload(a, layout);
      appended += layout.format == Format::AppendedRaw ? p.header + p.body : encode64(p, layout);
      return head;
    }
  }
  return head;
}

std::string writeVts(const Piece& piece, const Layout& layout) {
  std::string appended;
  std::string arrays;
  for (const Array& a : piece.pointData) arrays += "        " + dataArray(a, layout, appended);
  const std::string points = dataArray(piece.points, layout, appended);
  const std::string extent = extentText(piece.extent);
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"1.0\" byte_order=\"" +
                    std::string(layout.bigEndian ? "BigEndian" : "LittleEndian") + "\" header_type=\"" +
                    (layout.uint64Header ? "UInt64" : "UInt32") + "\"" +
                    (layout.zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n" +
                    "  <StructuredGrid WholeExtent=\"" + extent + "\">\n    <Piece Extent=\"" + extent + "\">\n" +
                    "      <PointData Scalars=\"Density\">\n" + arrays + "      </PointData>\n" +
                    "      <CellData>\n      </CellData>\n      <Points>\n        " + points + "      </Points>\n" +
                    "    </Piece>\n  </StructuredGrid>\n";
  if (layout.format == Format::AppendedRaw || layout.format == Format::AppendedBase64) {
    xml += std::string("  <AppendedData encoding=\"") + (layout.format == Format::AppendedRaw ? "raw" : "base64") +
           "\">\n   _" + appended + "\n  </AppendedData>\n";
  }
  return xml + "</VTKFile>\n";
}

void writeFile(const fs::path& path, std::string_view text) {
  // A fresh file, not a truncated one: ext4 flushes a truncated-and-rewritten file on close,
  // which makes the truncation loops below take seconds.
  fs::remove(path);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  ASSERT_TRUE(out) << path;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A ni×nj×nk piece with a Density scalar and a Velocity vector. Values are rounded to the
// written type so that every encoding must give them back exactly.
Piece makePiece(int ni, int nj, int nk, const std::string& type) {
  const auto round = [&](double v) { return type == "Float32" ? static_cast<double>(static_cast<float>(v)) : v; };
  Piece p;
  p.extent = {2, 2 + ni - 1, -1, -1 + nj - 1, 0, nk - 1};  // not starting at 0: dims come from differences
  p.points = {"Points", type, 3, {}, std::nullopt};
  Array density{"Density", type, 1, {}, std::nullopt};
  Array velocity{"Velocity", type, 3, {}, std::nullopt};
  int n = 0;
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < nj; ++j) {
      for (int i = 0; i < ni; ++i, ++n) {
        p.points.values.push_back(round(i * 0.5 + 0.01 * j));
        p.points.values.push_back(round(j * 0.25 - 0.003 * k));
        p.points.values.push_back(round(k * 1.5 + 0.0007 * i));
        density.values.push_back(round(1.0 + 0.1 * std::sin(n)));
        velocity.values.push_back(round(std::cos(n)));
        velocity.values.push_back(round(std::sin(2.0 * n) * 1e-7));
        velocity.values.push_back(round(n * 1e30));
      }
    }
  }
  p.pointData = {density, velocity};
  return p;
}

void expectSame(const StructuredGrid& g, const Piece& p) {
  for (int e = 0; e < 6; ++e) EXPECT_EQ(g.extent[e], p.extent[static_cast<std::size_t>(e)]) << "extent " << e;
  const Dims dims{p.extent[1] - p.extent[0] + 1, p.extent[3] - p.extent[2] + 1, p.extent[5] - p.extent[4] + 1};
  EXPECT_EQ(g.zone.dims(), dims);
  ASSERT_EQ(g.zone.coords().size() * 3, p.points.values.size());
  for (std::size_t n = 0; n < g.zone.coords().size(); ++n) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_EQ(g.zone.coords()[n][a], p.points.values[3 * n + static_cast<std::size_t>(a)]) << "node " << n;
    }
  }
  ASSERT_EQ(g.pointData.size(), p.pointData.size());
  for (std::size_t a = 0; a < p.pointData.size(); ++a) {
    EXPECT_EQ(g.pointData[a].name, p.pointData[a].name);
    EXPECT_EQ(g.pointData[a].components, p.pointData[a].components);
    EXPECT_EQ(g.pointData[a].values, p.pointData[a].values) << p.pointData[a].name;
  }
}

void roundTrip(const Layout& layout, const std::string& type = "Float32") {
  test::TempDir dir;
  const Piece piece = makePiece(5, 4, 3, type);
  const fs::path file = dir.path() / "written.vts";
  writeFile(file, writeVts(piece, layout));
  auto g = readVts(file);
  ASSERT_TRUE(g) << g.error().message;
  EXPECT_EQ(g->zone.name(), "written");
  expectSame(*g, piece);
}

// Writes `text` and reads it back, expecting a failure whose message holds `needle`.
Error expectError(const std::string& text, const std::string& needle, const Options& options = {}) {
  test::TempDir dir;
  const fs::path file = dir.path() / "bad.vts";
  writeFile(file, text);
  auto g = readVts(file, options);
  if (g) {
    ADD_FAILURE() << "read a bad file without error; expected one naming '" << needle << "'";
    return {};
  }
  EXPECT_NE(g.error().message.find(needle), std::string::npos) << g.error().message;
  EXPECT_NE(g.error().message.find(file.string()), std::string::npos) << g.error().message;
  return g.error();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// --- The real combustor pieces -----------------------------------------------------------------

struct RealPiece {
  const char* file;
  std::array<int, 6> extent;
  std::vector<int> combustorI;
};

std::vector<RealPiece> realPieces() {
  return {
      {"combustor/vts-pieces/multicomb_0.vts", {0, 5, 0, 11, 0, 8}, {0, 3, 6, 9, 12, 13}},
      {"combustor/vts-pieces/multicomb_1.vts", {4, 11, 0, 11, 0, 8}, {13, 16, 19, 22, 25, 28, 31, 32}},
      {"combustor/vts-pieces/multicomb_2.vts", {10, 18, 0, 11, 0, 8}, {32, 35, 38, 41, 44, 47, 50, 53, 56}},
  };
}

// j and k every 3rd combustor index plus the last one (README).
std::vector<int> everyThird(int n) {
  std::vector<int> out;
  for (int v = 0; v < n; v += 3) out.push_back(v);
  if (out.back() != n - 1) out.push_back(n - 1);
  return out;
}

TEST(VtkRealDataTest, CombustorPiecesMatchPlot3dNodeForNode) {
  WARPVIS_SHARED_DATA(xyz, "combustor/combxyz.bin");
  WARPVIS_SHARED_DATA(q, "combustor/combq.bin");
  auto grid = plot3d::readGrid(xyz);
  ASSERT_TRUE(grid) << grid.error().message;
  auto solution = plot3d::readSolution(q, grid->zones);
  ASSERT_TRUE(solution) << solution.error().message;
  const Zone& comb = grid->zones[0];
  const plot3d::SolutionBlock& qb = solution->blocks[0];
  const std::vector<int> js = everyThird(33), ks = everyThird(25);
  ASSERT_EQ(js.size(), 12u);
  ASSERT_EQ(ks.size(), 9u);

  for (const RealPiece& rp : realPieces()) {
    WARPVIS_SHARED_DATA(path, rp.file);
    SCOPED_TRACE(rp.file);
    auto g = readVts(path);
    ASSERT_TRUE(g) << g.error().message;
    for (int e = 0; e < 6; ++e) EXPECT_EQ(g->extent[e], rp.extent[static_cast<std::size_t>(e)]);
    const Dims dims{static_cast<std::int64_t>(rp.combustorI.size()), 12, 9};
    ASSERT_EQ(g->zone.dims(), dims);
    EXPECT_EQ(dims.ni, rp.extent[1] - rp.extent[0] + 1);
    EXPECT_EQ(g->zone.name(), path.stem().string());

    ASSERT_EQ(g->pointData.size(), 3u);
    EXPECT_EQ(g->pointData[0].name, "Density");
    EXPECT_EQ(g->pointData[0].components, 1);
    EXPECT_EQ(g->pointData[1].name, "Momentum");
    EXPECT_EQ(g->pointData[1].components, 3);
    EXPECT_EQ(g->pointData[2].name, "StagnationEnergy");
    EXPECT_EQ(g->pointData[2].components, 1);
    for (const PointArray& a : g->pointData) {
      EXPECT_EQ(a.values.size(), static_cast<std::size_t>(dims.nodes() * a.components)) << a.name;
    }

    for (std::int64_t k = 0; k < dims.nk; ++k) {
      for (std::int64_t j = 0; j < dims.nj; ++j) {
        for (std::int64_t i = 0; i < dims.ni; ++i) {
          const std::int64_t ci = rp.combustorI[static_cast<std::size_t>(i)];
          const std::int64_t cj = js[static_cast<std::size_t>(j)], ck = ks[static_cast<std::size_t>(k)];
          const auto n = static_cast<std::size_t>(dims.index(i, j, k));
          const auto cn = static_cast<std::size_t>(comb.dims().index(ci, cj, ck));
          ASSERT_EQ(g->zone.node(i, j, k), comb.node(ci, cj, ck)) << "node " << i << "," << j << "," << k;
          ASSERT_EQ(g->pointData[0].values[n], qb.q[0][cn]) << "density at " << i << "," << j << "," << k;
          for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(g->pointData[1].values[3 * n + static_cast<std::size_t>(c)],
                      qb.q[static_cast<std::size_t>(c) + 1][cn])
                << "momentum " << c << " at " << i << "," << j << "," << k;
          }
          ASSERT_EQ(g->pointData[2].values[n], 0.0);
        }
      }
    }
  }
}

TEST(VtkRealDataTest, CombustorDensityRangesAndBoundsMatchReadme) {
  const std::array<std::pair<float, float>, 3> density{
      {{0.20300934f, 0.71041924f}, {0.19899878f, 0.63863856f}, {0.21289228f, 0.63989735f}}};
  Aabb box{glm::dvec3(std::numeric_limits<double>::infinity()), glm::dvec3(-std::numeric_limits<double>::infinity())};
  std::vector<StructuredGrid> pieces;
  for (std::size_t p = 0; p < 3; ++p) {
    WARPVIS_SHARED_DATA(path, realPieces()[p].file);
    auto g = readVts(path);
    ASSERT_TRUE(g) << g.error().message;
    const auto& d = g->pointData[0].values;
    const auto [lo, hi] = std::minmax_element(d.begin(), d.end());
    EXPECT_EQ(static_cast<float>(*lo), density[p].first) << p;
    EXPECT_EQ(static_cast<float>(*hi), density[p].second) << p;
    box.lo = glm::min(box.lo, g->zone.bounds().lo);
    box.hi = glm::max(box.hi, g->zone.bounds().hi);
    pieces.push_back(std::move(*g));
  }
  // The README prints bounds to 7 digits: half a unit of the last one.
  EXPECT_NEAR(box.lo.x, 0.0, 5e-7);
  EXPECT_NEAR(box.hi.x, 16.51, 5e-6);
  EXPECT_NEAR(box.lo.y, -5.662141, 5e-7);
  EXPECT_NEAR(box.hi.y, 5.662141, 5e-7);
  EXPECT_NEAR(box.lo.z, 23.3738, 5e-5);
  EXPECT_NEAR(box.hi.z, 36.19326, 5e-6);
  // Neighbouring pieces share their boundary planes: the last i of one is the first of the next.
  for (std::size_t p = 0; p + 1 < pieces.size(); ++p) {
    const Zone& a = pieces[p].zone;
    const Zone& b = pieces[p + 1].zone;
    for (std::int64_t k = 0; k < a.dims().nk; ++k) {
      for (std::int64_t j = 0; j < a.dims().nj; ++j) ASSERT_EQ(a.node(a.dims().ni - 1, j, k), b.node(0, j, k));
    }
  }
}

TEST(VtkRealDataTest, CombustorFileIsAppendedBase64WithSeparatelyPaddedHeaders) {
  // The layout the reader must handle: compressed appended base64, each header its own base64
  // run ("…AAA==eJx…"), offsets counted in characters after the '_'.
  WARPVIS_SHARED_DATA(path, "combustor/vts-pieces/multicomb_0.vts");
  const std::string text = readFile(path);
  EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(text.find("<AppendedData encoding=\"base64\">"), std::string::npos);
  EXPECT_NE(text.find("_AQAAAACAAAAgCgAAHggAAA==eJx"), std::string::npos);
}

TEST(VtkRealDataTest, TruncatedCombustorPieceIsAnErrorAtEveryLength) {
  WARPVIS_SHARED_DATA(path, "combustor/vts-pieces/multicomb_0.vts");
  const std::string text = readFile(path);
  const std::size_t end = text.rfind("</VTKFile>");
  ASSERT_NE(end, std::string::npos);
  test::TempDir dir;
  const fs::path file = dir.path() / "cut.vts";
  for (std::size_t len = 0; len < end + 9; ++len) {
    writeFile(file, std::string_view(text).substr(0, len));
    auto g = readVts(file);
    ASSERT_FALSE(g) << "cut at " << len << " bytes read without error";
    EXPECT_EQ(g.error().code, ErrorCode::BadData) << len;
  }
}

TEST(VtkRealDataTest, LimitIsCheckedBeforeReading) {
  WARPVIS_SHARED_DATA(path, "combustor/vts-pieces/multicomb_0.vts");
  auto g = readVts(path, Options{.maxBytes = 1000});
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::LimitExceeded) << g.error().message;
}

// --- Every encoding, written here and read back exactly ---------------------------------------

TEST(VtkEncodingTest, Ascii) {
  roundTrip({.format = Format::Ascii});
}

TEST(VtkEncodingTest, AsciiFloat64) {
  roundTrip({.format = Format::Ascii}, "Float64");
}

TEST(VtkEncodingTest, InlineBinary) {
  roundTrip({.format = Format::Binary});
}

TEST(VtkEncodingTest, InlineBinaryHeaderAndDataInOneBase64Run) {
  roundTrip({.format = Format::Binary, .jointBase64 = true});
}

TEST(VtkEncodingTest, InlineBinaryWrappedBase64) {
  roundTrip({.format = Format::Binary, .zlib = true, .wrapBase64 = true});
}

TEST(VtkEncodingTest, InlineBinaryZlibManyBlocks) {
  roundTrip({.format = Format::Binary, .zlib = true});
}

TEST(VtkEncodingTest, InlineBinaryZlibJointBase64) {
  roundTrip({.format = Format::Binary, .zlib = true, .jointBase64 = true});
}

TEST(VtkEncodingTest, ZlibLastBlockFull) {
  // 5×4×3 nodes × 4 bytes = 240 bytes of Density: 48-byte blocks leave no partial last block
  // (header's last size 0), while the 720-byte vectors do too; 100-byte blocks leave partial ones.
  roundTrip({.format = Format::AppendedRaw, .zlib = true, .blockSize = 48});
  roundTrip({.format = Format::AppendedRaw, .zlib = true, .blockSize = 100});
  roundTrip({.format = Format::AppendedRaw, .zlib = true, .blockSize = 1 << 15});  // one block
}

TEST(VtkEncodingTest, AppendedRaw) {
  roundTrip({.format = Format::AppendedRaw});
}

TEST(VtkEncodingTest, AppendedRawZlib) {
  roundTrip({.format = Format::AppendedRaw, .zlib = true});
}

TEST(VtkEncodingTest, AppendedBase64) {
  roundTrip({.format = Format::AppendedBase64});
}

TEST(VtkEncodingTest, AppendedBase64Zlib) {
  roundTrip({.format = Format::AppendedBase64, .zlib = true});
}

TEST(VtkEncodingTest, UInt64Header) {
  roundTrip({.format = Format::AppendedRaw, .uint64Header = true});
  roundTrip({.format = Format::Binary, .zlib = true, .uint64Header = true});
  roundTrip({.format = Format::AppendedBase64, .zlib = true, .uint64Header = true});
}

TEST(VtkEncodingTest, BigEndian) {
  roundTrip({.format = Format::AppendedRaw, .bigEndian = true});
  roundTrip({.format = Format::Binary, .zlib = true, .uint64Header = true, .bigEndian = true});
  roundTrip({.format = Format::AppendedBase64, .zlib = true, .bigEndian = true}, "Float64");
}

TEST(VtkEncodingTest, Float64) {
  roundTrip({.format = Format::AppendedRaw}, "Float64");
  roundTrip({.format = Format::Binary, .zlib = true}, "Float64");
}

TEST(VtkEncodingTest, IntegerTypes) {
  Piece piece = makePiece(3, 3, 2, "Float64");
  const std::vector<std::pair<std::string, double>> types{
      {"Int8", -128},  {"UInt8", 255},          {"Int16", -32768}, {"UInt16", 65535},
      {"Int32", -2e9}, {"UInt32", 4294967295.}, {"Int64", -1e15},  {"UInt64", 9007199254740992.}};
  for (const auto& [type, extreme] : types) {
    Array a{type, type, 1, std::vector<double>(18, 1.0), std::nullopt};
    a.values[0] = extreme;
    a.values[17] = 0;
    piece.pointData.push_back(a);
  }
  for (const Layout& layout : {Layout{.format = Format::AppendedRaw, .bigEndian = true},
                               Layout{.format = Format::Binary, .zlib = true}, Layout{.format = Format::Ascii}}) {
    test::TempDir dir;
    writeFile(dir.path() / "ints.vts", writeVts(piece, layout));
    auto g = readVts(dir.path() / "ints.vts");
    ASSERT_TRUE(g) << g.error().message;
    expectSame(*g, piece);
  }
}

// --- Bad input ---------------------------------------------------------------------------------

std::string goodFile(const Layout& layout) {
  return writeVts(makePiece(4, 3, 2, "Float32"), layout);
}

TEST(VtkBadInputTest, TruncatedWrittenFilesAreErrorsAtEveryLength) {
  test::TempDir dir;
  const fs::path file = dir.path() / "cut.vts";
  for (const Layout& layout :
       {Layout{.format = Format::AppendedRaw, .zlib = true}, Layout{.format = Format::AppendedRaw},
        Layout{.format = Format::AppendedBase64, .zlib = true}, Layout{.format = Format::Binary, .zlib = true},
        Layout{.format = Format::Ascii}}) {
    const std::string text = goodFile(layout);
    const std::size_t end = text.rfind("</VTKFile>") + std::strlen("</VTKFile>");
    for (std::size_t len = 0; len < end; ++len) {
      writeFile(file, std::string_view(text).substr(0, len));
      auto g = readVts(file);
      ASSERT_FALSE(g) << "format " << static_cast<int>(layout.format) << " cut at " << len << " of " << end;
      ASSERT_FALSE(g.error().message.empty());
    }
  }
}

TEST(VtkBadInputTest, MissingFile) {
  auto g = readVts("/nonexistent/folder/none.vts");
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().code, ErrorCode::NotFound);
  EXPECT_NE(g.error().message.find("none.vts"), std::string::npos);
}

// Overrides the Density payload of a 4×3×2 Float32 piece (96 bytes of data) with `bytes`.
std::string withDensityPayload(const Layout& layout, const std::string& bytes) {
  Piece piece = makePiece(4, 3, 2, "Float32");
  piece.pointData[0].payload = bytes;
  return writeVts(piece, layout);
}

TEST(VtkBadInputTest, HeaderDeclaringMoreBytesThanPresent) {
  // The byte count is right (96) but only 40 bytes follow.
  const Layout bin{.format = Format::Binary};
  expectError(withDensityPayload(bin, headerInt(96, bin) + std::string(40, '\1')),
              "<DataArray Name='Density'>: the base64 text ends");
  // One block said to hold 5000 compressed bytes, of which 3 are there.
  const Layout comp{.format = Format::Binary, .zlib = true};
  expectError(withDensityPayload(
                  comp, headerInt(1, comp) + headerInt(96, comp) + headerInt(0, comp) + headerInt(5000, comp) + "xyz"),
              "more compressed bytes than follow: block 0 of 1 needs 5000");
  // A byte count that does not match the extent.
  const Layout raw{.format = Format::AppendedRaw};
  expectError(withDensityPayload(raw, headerInt(100, raw) + std::string(100, '\0')),
              "the header declares 100 bytes of data, expected 96");
}

TEST(VtkBadInputTest, RawAppendedArrayRunningPastTheEnd) {
  const Layout raw{.format = Format::AppendedRaw};
  std::string text = writeVts(makePiece(4, 3, 2, "Float32"), raw);
  // Density moves to the end of the appended data: a right byte count (96), then 40 bytes.
  const std::size_t marker = text.find('_', text.find("<AppendedData")) + 1;
  const std::size_t dataSize = text.find("\n  </AppendedData>") - marker;
  text = replaced(text, "\n  </AppendedData>", headerInt(96, raw) + std::string(40, '\7') + "\n  </AppendedData>");
  text = replaced(
      text, "Name=\"Density\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\"",
      "Name=\"Density\" NumberOfComponents=\"1\" format=\"appended\" offset=\"" + std::to_string(dataSize) + "\"");
  expectError(text, "<DataArray Name='Density'>: the appended data ends 43 bytes after byte 4");
  text = replaced(text, "offset=\"" + std::to_string(dataSize) + "\"", "offset=\"999999\"");
  expectError(text, "offset=999999 is past the end of the appended data");
}

TEST(VtkBadInputTest, CompressionHeaderSizesAreCheckedBeforeAllocating) {
  const Layout comp{.format = Format::AppendedRaw, .zlib = true, .uint64Header = true};
  // A 2^40-byte block: over the default 16 GiB limit.
  Error e = expectError(withDensityPayload(comp, headerInt(1, comp) + headerInt(std::uint64_t{1} << 40, comp) +
                                                     headerInt(0, comp) + headerInt(10, comp)),
                        "block size");
  EXPECT_EQ(e.code, ErrorCode::LimitExceeded);
  // 2^62 blocks of 2^30 bytes: the total would overflow.
  e = expectError(
      withDensityPayload(comp, headerInt(std::uint64_t{1} << 62, comp) + headerInt(1 << 30, comp) + headerInt(0, comp)),
      "blocks of");
  EXPECT_EQ(e.code, ErrorCode::LimitExceeded);
  // 4 billion blocks of 1 byte: in the limit, but not the 96 bytes the extent needs.
  e = expectError(withDensityPayload(comp, headerInt(4000000000u, comp) + headerInt(1, comp) + headerInt(0, comp)),
                  "expected 96");
  EXPECT_EQ(e.code, ErrorCode::BadData);
  // Last block larger than a block.
  expectError(withDensityPayload(comp, headerInt(2, comp) + headerInt(48, comp) + headerInt(49, comp)),
              "exceeds its block size");
  // The declared decompressed size against a limit the file itself is well under.
  const std::string small = withDensityPayload(comp, headerInt(3, comp) + headerInt(50000, comp) + headerInt(0, comp));
  const Options limit{.maxBytes = static_cast<std::int64_t>(small.size()) + 1000};
  e = expectError(small, "the compression header's block size declares 50000 bytes, over the limit", limit);
  EXPECT_EQ(e.code, ErrorCode::LimitExceeded);
  e = expectError(withDensityPayload(comp, headerInt(100, comp) + headerInt(1000, comp) + headerInt(0, comp)),
                  "declares 100 blocks of 1000 bytes, over the limit", limit);
  EXPECT_EQ(e.code, ErrorCode::LimitExceeded);
  // Components × nodes against the limit, before any data is read.
  const std::string many =
      replaced(goodFile({.format = Format::Binary}), "NumberOfComponents=\"1\"", "NumberOfComponents=\"100000\"");
  e = expectError(many, "components exceed the limit",
                  Options{.maxBytes = static_cast<std::int64_t>(many.size()) + 1000});
  EXPECT_EQ(e.code, ErrorCode::LimitExceeded);
}

TEST(VtkBadInputTest, HugeDeclaredExtentDoesNotAllocateIt) {
  // 1000×1000×500 nodes fit the default limit (12 GB of coordinates) but not the file.
  const std::string huge = "<Piece Extent=\"0 999 0 999 0 499\"";
  const auto declare = [&](const std::string& text) {
    return replaced(replaced(text, "WholeExtent=\"0 3 0 2 0 1\"", "WholeExtent=\"0 999 0 999 0 499\""),
                    "<Piece Extent=\"0 3 0 2 0 1\"", huge);
  };
  Piece piece = makePiece(4, 3, 2, "Float32");
  piece.extent = {0, 3, 0, 2, 0, 1};
  expectError(declare(writeVts(piece, {.format = Format::Ascii})), "holds 72 values, expected 1500000000");
  expectError(declare(writeVts(piece, {.format = Format::AppendedRaw})), "expected 6000000000");
  // A compression header that agrees with the extent: one 6 GB block from 10 bytes.
  const Layout comp{.format = Format::AppendedRaw, .zlib = true, .uint64Header = true};
  piece.points.payload = headerInt(1, comp) + headerInt(6000000000u, comp) + headerInt(0, comp) + headerInt(10, comp) +
                         std::string(10, 'x');
  expectError(declare(writeVts(piece, comp)), "10 compressed bytes cannot inflate to the declared 6000000000");
}

TEST(VtkBadInputTest, RandomlyCorruptedBytesNeverCrash) {
  // Whatever a flipped byte does, the reader returns a grid or an error: run under ASan to see
  // that no read strays.
  test::TempDir dir;
  const fs::path file = dir.path() / "flipped.vts";
  std::uint32_t state = 12345;
  const auto next = [&] { return state = state * 1664525u + 1013904223u; };
  int errors = 0;
  for (const Layout& layout : {Layout{.format = Format::AppendedRaw, .zlib = true},
                               Layout{.format = Format::AppendedBase64, .zlib = true, .uint64Header = true},
                               Layout{.format = Format::Binary}, Layout{.format = Format::Ascii}}) {
    const std::string text = goodFile(layout);
    for (int trial = 0; trial < 400; ++trial) {
      std::string bad = text;
      for (int f = 0; f < 3; ++f) bad[(next() >> 8) % bad.size()] = static_cast<char>(next() >> 24);
      writeFile(file, bad);
      auto g = readVts(file);
      if (!g) {
        ++errors;
        ASSERT_FALSE(g.error().message.empty());
      }
    }
  }
  EXPECT_GT(errors, 0);
}

TEST(VtkBadInputTest, CorruptZlibStream) {
  const Layout comp{.format = Format::Binary, .zlib = true, .blockSize = 1 << 15};
  Piece piece = makePiece(4, 3, 2, "Float32");
  Payload p = payload(piece.pointData[0], comp);
  // Flip bytes in the middle of the deflate stream (after the 2-byte zlib header).
  for (std::size_t b = 4; b < p.body.size() - 4; b += 3) p.body[b] = static_cast<char>(p.body[b] ^ 0x5a);
  piece.pointData[0].payload = p.header + p.body;
  expectError(writeVts(piece, comp), "does not inflate to its declared 96 bytes");
  // Not zlib at all.
  piece.pointData[0].payload = p.header.substr(0, 12) + headerInt(10, comp) + "not zlib!!";
  expectError(writeVts(piece, comp), "zlib stream is corrupt");
  // A valid stream of the wrong length.
  std::string small(compressBound(10), '\0');
  uLongf size = small.size();
  const std::string ten(10, 'a');
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(small.data()), &size, reinterpret_cast<const Bytef*>(ten.data()), 10),
            Z_OK);
  small.resize(size);
  piece.pointData[0].payload = p.header.substr(0, 12) + headerInt(small.size(), comp) + small;
  expectError(writeVts(piece, comp), "inflates to 10 bytes, the header declares 96");
}

TEST(VtkBadInputTest, UnknownEncodingFormatTypeAndCompressor) {
  const std::string appended = goodFile({.format = Format::AppendedBase64});
  expectError(replaced(appended, "encoding=\"base64\"", "encoding=\"hex\""),
              "<AppendedData encoding='hex'>: expected raw or base64");
  const std::string binary = goodFile({.format = Format::Binary, .zlib = true});
  expectError(replaced(binary, "format=\"binary\"", "format=\"hex\""),
              "<DataArray Name='Density'>: format='hex' is not ascii, binary or appended");
  expectError(replaced(binary, "type=\"Float32\" Name=\"Velocity\"", "type=\"Float16\" Name=\"Velocity\""),
              "<DataArray Name='Velocity'>: type='Float16' is not one of");
  expectError(replaced(binary, "vtkZLibDataCompressor", "vtkLZ4DataCompressor"),
              "compressor='vtkLZ4DataCompressor'>: not supported");
  expectError(replaced(binary, "header_type=\"UInt32\"", "header_type=\"UInt16\""),
              "header_type='UInt16'>: expected UInt32 or UInt64");
  expectError(replaced(binary, "byte_order=\"LittleEndian\"", "byte_order=\"Middle\""),
              "byte_order='Middle'>: expected LittleEndian or BigEndian");
  expectError(replaced(binary, "type=\"StructuredGrid\"", "type=\"UnstructuredGrid\""),
              "type='UnstructuredGrid'>: expected type='StructuredGrid'");
  expectError(replaced(binary, "NumberOfComponents=\"3\"", "NumberOfComponents=\"-3\""),
              "NumberOfComponents='-3' is not a positive integer");
}

TEST(VtkBadInputTest, BadBase64) {
  std::string text = goodFile({.format = Format::Binary});
  const std::size_t at = text.find("format=\"binary\">") + std::strlen("format=\"binary\">") + 10;
  text[at] = '*';
  expectError(text, "is '*' (0x2a), not a base64 character");
}

TEST(VtkBadInputTest, MissingPoints) {
  std::string text = goodFile({.format = Format::Ascii});
  const auto from = text.find("      <Points>");
  const auto to = text.find("</Points>") + std::strlen("</Points>\n");
  text.erase(from, to - from);
  expectError(text, "<Piece> has no <Points>");
  expectError(replaced(goodFile({.format = Format::Ascii}), "NumberOfComponents=\"3\" format=\"ascii\">0 ",
                       "NumberOfComponents=\"2\" format=\"ascii\">0 "),
              "<Points><DataArray>: NumberOfComponents=2, expected 3");
}

TEST(VtkBadInputTest, ExtentDoesNotMatchArrayLength) {
  const std::string ascii = goodFile({.format = Format::Ascii});
  // One more i-plane than the arrays hold.
  expectError(replaced(replaced(ascii, "WholeExtent=\"2 5 -1 1 0 1\"", "WholeExtent=\"2 6 -1 1 0 1\""),
                       "Extent=\"2 5 -1 1 0 1\"", "Extent=\"2 6 -1 1 0 1\""),
              "holds 72 values, expected 90");
  const std::string binary = goodFile({.format = Format::AppendedRaw, .zlib = true});
  expectError(replaced(replaced(binary, "WholeExtent=\"2 5 -1 1 0 1\"", "WholeExtent=\"2 4 -1 1 0 1\""),
                       "Extent=\"2 5 -1 1 0 1\"", "Extent=\"2 4 -1 1 0 1\""),
              "uncompressed bytes");
  expectError(replaced(ascii, "<Piece Extent=\"2 5 -1 1 0 1\"", "<Piece Extent=\"2 5 -1 2 0 1\""),
              "is not inside WholeExtent");
  expectError(replaced(ascii, "WholeExtent=\"2 5 -1 1 0 1\"", "WholeExtent=\"2 5 -1 1 0\""), "is not six integers");
}

TEST(VtkBadInputTest, FlatPieceManyPiecesAndNonFiniteCoordinates) {
  Piece flat = makePiece(4, 3, 1, "Float32");
  expectError(writeVts(flat, {.format = Format::Ascii}), "are not a 3D grid");
  const std::string text = goodFile({.format = Format::Ascii});
  const auto from = text.find("    <Piece");
  const auto to = text.find("</Piece>") + std::strlen("</Piece>\n");
  std::string twice = text;
  twice.insert(to, text.substr(from, to - from));
  expectError(twice, "holds 2 <Piece> elements");
  expectError(
      replaced(text, "NumberOfComponents=\"3\" format=\"ascii\">0 ", "NumberOfComponents=\"3\" format=\"ascii\">nan "),
      "non-finite coordinate");
}

// --- .pvd collections --------------------------------------------------------------------------

std::string pvd(const std::string& dataSets) {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n" + dataSets +
         "  </Collection>\n</VTKFile>\n";
}

TEST(VtkPvdTest, ThreeTimestepsSortedAndResolvedAgainstTheFolder) {
  test::TempDir dir;
  fs::create_directories(dir.path() / "steps");
  const Layout layout{.format = Format::AppendedRaw, .zlib = true};
  for (const char* name : {"t0.vts", "t1.vts", "t2.vts"}) {
    writeFile(dir.path() / "steps" / name, writeVts(makePiece(3, 3, 3, "Float32"), layout));
  }
  writeFile(dir.path() / "series.pvd",
            pvd("    <DataSet timestep=\"2.5\" part=\"0\" file=\"steps/t2.vts\"/>\n"
                "    <DataSet timestep=\"0\" part=\"1\" file=\"steps/t1.vts\"/>\n"
                "    <DataSet timestep=\"1e-3\" group=\"\" part=\"0\" file=\"steps/t0.vts\"/>\n"
                "    <DataSet timestep=\"0\" part=\"0\" file=\"steps/t0.vts\"/>\n"));
  auto entries = readPvd(dir.path() / "series.pvd");
  ASSERT_TRUE(entries) << entries.error().message;
  ASSERT_EQ(entries->size(), 4u);
  EXPECT_EQ((*entries)[0].time, 0.0);
  EXPECT_EQ((*entries)[0].part, 0);
  EXPECT_EQ((*entries)[0].file, dir.path() / "steps" / "t0.vts");
  EXPECT_EQ((*entries)[1].time, 0.0);
  EXPECT_EQ((*entries)[1].part, 1);
  EXPECT_EQ((*entries)[1].file, dir.path() / "steps" / "t1.vts");
  EXPECT_EQ((*entries)[2].time, 1e-3);
  EXPECT_EQ((*entries)[3].time, 2.5);
  EXPECT_EQ((*entries)[3].file, dir.path() / "steps" / "t2.vts");
  for (const PvdEntry& e : *entries) {
    auto g = readVts(e.file);
    EXPECT_TRUE(g) << g.error().message;
  }
}

Error expectPvdError(const std::string& text, const std::string& needle) {
  test::TempDir dir;
  writeFile(dir.path() / "bad.pvd", text);
  auto entries = readPvd(dir.path() / "bad.pvd");
  if (entries) {
    ADD_FAILURE() << "read a bad .pvd without error; expected one naming '" << needle << "'";
    return {};
  }
  EXPECT_NE(entries.error().message.find(needle), std::string::npos) << entries.error().message;
  return entries.error();
}

TEST(VtkPvdTest, RefusesPathsLeavingTheFolderAndBadAttributes) {
  expectPvdError(pvd("<DataSet timestep=\"0\" file=\"../x.vts\"/>"), "<DataSet file='../x.vts'>: the file leaves");
  expectPvdError(pvd("<DataSet timestep=\"0\" file=\"a/../../x.vts\"/>"), "'..' is refused");
  expectPvdError(pvd("<DataSet timestep=\"0\" file=\"/etc/x.vts\"/>"), "must be a relative path");
  expectPvdError(pvd("<DataSet timestep=\"0\"/>"), "the file attribute is missing");
  expectPvdError(pvd("<DataSet timestep=\"soon\" file=\"x.vts\"/>"), "timestep='soon' is not a finite number");
  expectPvdError(pvd("<DataSet part=\"1.5\" file=\"x.vts\"/>"), "part='1.5' is not an integer");
  expectPvdError(pvd(""), "holds no <DataSet>");
  expectPvdError("<VTKFile type=\"StructuredGrid\"><Collection/></VTKFile>", "expected type='Collection'");
  expectPvdError("<VTKFile type=\"Collection\"><Collection>", "not valid XML");
  auto missing = readPvd("/nonexistent/series.pvd");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
}

}  // namespace
}  // namespace warpvis::grid::vtk
