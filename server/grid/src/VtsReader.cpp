#include <warpvis/grid/Vtk.h>

#include "VtkDataArray.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <pugixml.hpp>

namespace warpvis::grid::vtk {
namespace {

namespace fs = std::filesystem;
using detail::BinaryLayout;
using detail::EncodedBytes;
using detail::ScalarType;

Error bad(const std::string& where, const std::string& what) {
  return makeError(ErrorCode::BadData, where + ": " + what);
}

// Re-raises an error of a lower layer with the file and element in front of its message.
Error within(const std::string& where, const Error& e) {
  return makeError(e.code, where + ": " + e.message);
}

Result<std::string> slurp(const fs::path& path, std::int64_t maxBytes) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    return makeError(ErrorCode::NotFound, path.string() + ": no such file");
  }
  const auto size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::NotFound, path.string() + ": cannot read (" + ec.message() + ")");
  if (static_cast<std::int64_t>(size) > maxBytes) {
    return makeError(ErrorCode::LimitExceeded, path.string() + ": " + std::to_string(size) +
                                                   " bytes exceed the file size limit of " + std::to_string(maxBytes));
  }
  std::string bytes(static_cast<std::size_t>(size), '\0');
  std::ifstream in(path, std::ios::binary);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    return makeError(ErrorCode::BadData, path.string() + ": short read");
  }
  return bytes;
}

// --- Splitting off the appended data ------------------------------------------------------------

// Raw appended data is arbitrary bytes ('<', '&', NUL…) that no XML parser accepts, so the
// section between "<AppendedData …>_" and the last "</AppendedData>" is cut out before parsing.
struct SplitFile {
  std::string xml;            // the file with the appended bytes removed
  std::string_view appended;  // the bytes after the '_' marker (a view into the file's text)
  bool hasAppended = false;
};

Result<SplitFile> splitAppended(const std::string& text, const std::string& file) {
  SplitFile out;
  const auto open = text.find("<AppendedData");
  if (open == std::string::npos) {
    out.xml = text;
    return out;
  }
  const auto tagEnd = text.find('>', open);
  if (tagEnd == std::string::npos) return bad(file, "the <AppendedData> start tag is not closed (truncated file?)");
  auto marker = tagEnd + 1;
  while (marker < text.size() &&
         (text[marker] == ' ' || text[marker] == '\n' || text[marker] == '\r' || text[marker] == '\t')) {
    ++marker;
  }
  if (marker >= text.size() || text[marker] != '_') {
    return bad(file, "<AppendedData>: expected the '_' marker before the appended data (truncated file?)");
  }
  const auto close = text.rfind("</AppendedData>");
  if (close == std::string::npos || close < marker) {
    return bad(file, "<AppendedData>: the file ends inside the appended data, no </AppendedData> (truncated file?)");
  }
  out.xml = text.substr(0, tagEnd + 1) + text.substr(close);
  out.appended = std::string_view(text).substr(marker + 1, close - marker - 1);
  out.hasAppended = true;
  return out;
}

Result<void> parseXml(pugi::xml_document& doc, const std::string& xml, const std::string& file) {
  const pugi::xml_parse_result r = doc.load_buffer(xml.data(), xml.size());
  if (!r) {
    return bad(file, std::string("not valid XML at byte ") + std::to_string(r.offset) + ": " + r.description() +
                         " (truncated file?)");
  }
  return {};
}

Result<pugi::xml_node> vtkRoot(const pugi::xml_document& doc, const std::string& file, const std::string& type) {
  const pugi::xml_node root = doc.document_element();
  if (std::string_view(root.name()) != "VTKFile") {
    return bad(file, std::string("the root element is <") + root.name() + ">, expected <VTKFile>");
  }
  const std::string actual = root.attribute("type").value();
  if (actual != type) {
    return bad(file, "<VTKFile type='" + actual + "'>: expected type='" + type + "'");
  }
  return root;
}

// --- Attributes ---------------------------------------------------------------------------------

template <class T>
bool parseNumber(std::string_view s, T& out) {
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
}

Result<std::array<std::int64_t, 6>> parseExtent(const pugi::xml_node& node, const char* attr,
                                                const std::string& where) {
  const std::string text = node.attribute(attr).value();
  const std::string what = std::string(attr) + "='" + text + "'";
  if (node.attribute(attr).empty()) return bad(where, "the " + std::string(attr) + " attribute is missing");
  std::array<std::int64_t, 6> e{};
  std::size_t pos = 0, n = 0;
  // StructuredGrid::extent holds ints.
  constexpr std::int64_t kLo = std::numeric_limits<int>::min(), kHi = std::numeric_limits<int>::max();
  while (true) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n')) ++pos;
    if (pos >= text.size()) break;
    auto end = text.find_first_of(" \t\n", pos);
    if (end == std::string::npos) end = text.size();
    std::int64_t v = 0;
    if (n == 6 || !parseNumber(std::string_view(text).substr(pos, end - pos), v) || v < kLo || v > kHi) {
      return bad(where, what + " is not six integers x0 x1 y0 y1 z0 z1");
    }
    e[n++] = v;
    pos = end;
  }
  if (n != 6) return bad(where, what + " is not six integers x0 x1 y0 y1 z0 z1");
  for (std::size_t a = 0; a < 3; ++a) {
    if (e[2 * a] > e[2 * a + 1]) return bad(where, what + ": a lower bound exceeds its upper bound");
  }
  return e;
}

Result<BinaryLayout> parseLayout(const pugi::xml_node& root, const std::string& file, std::int64_t maxBytes) {
  BinaryLayout layout;
  layout.maxBytes = maxBytes;
  const std::string order = root.attribute("byte_order").as_string("LittleEndian");
  if (order == "BigEndian") {
    layout.bigEndian = true;
  } else if (order != "LittleEndian") {
    return bad(file, "<VTKFile byte_order='" + order + "'>: expected LittleEndian or BigEndian");
  }
  // Version 0.1 files have no header_type: their headers are UInt32.
  const std::string header = root.attribute("header_type").as_string("UInt32");
  if (header == "UInt64") {
    layout.headerBytes = 8;
  } else if (header != "UInt32") {
    return bad(file, "<VTKFile header_type='" + header + "'>: expected UInt32 or UInt64");
  }
  const std::string compressor = root.attribute("compressor").value();
  if (compressor == "vtkZLibDataCompressor") {
    layout.zlib = true;
  } else if (!compressor.empty()) {
    return bad(file, "<VTKFile compressor='" + compressor + "'>: not supported, only vtkZLibDataCompressor is");
  }
  return layout;
}

// --- Data arrays --------------------------------------------------------------------------------

struct Context {
  std::string file;
  BinaryLayout layout;
  std::string_view appended;
  bool hasAppended = false;
  bool appendedBase64 = false;
};

Result<std::string_view> appendedAt(const Context& ctx, const pugi::xml_node& node, const std::string& where) {
  if (!ctx.hasAppended) return bad(where, "format='appended' but the file has no <AppendedData>");
  const std::string text = node.attribute("offset").value();
  std::uint64_t offset = 0;
  if (!parseNumber(std::string_view(text), offset)) {
    return bad(where, "offset='" + text + "' is not a non-negative integer (format='appended' needs one)");
  }
  if (offset >= ctx.appended.size()) {
    return bad(where, "offset=" + text + " is past the end of the appended data (" +
                          std::to_string(ctx.appended.size()) + (ctx.appendedBase64 ? " characters)" : " bytes)"));
  }
  return ctx.appended.substr(static_cast<std::size_t>(offset));
}

Result<int> parseComponents(const pugi::xml_node& node, const std::string& where) {
  if (node.attribute("NumberOfComponents").empty()) return 1;
  const std::string text = node.attribute("NumberOfComponents").value();
  int n = 0;
  if (!parseNumber(std::string_view(text), n) || n < 1) {
    return bad(where, "NumberOfComponents='" + text + "' is not a positive integer");
  }
  return n;
}

Result<std::vector<double>> readValues(const Context& ctx, const pugi::xml_node& node, ScalarType type,
                                       std::uint64_t count, const std::string& where) {
  const std::string format = node.attribute("format").value();
  if (format == "ascii") {
    auto v = detail::parseAscii(node.child_value(), static_cast<std::size_t>(count));
    if (!v) return within(where, v.error());
    return v;
  }
  std::optional<EncodedBytes> in;
  if (format == "binary") {
    in = EncodedBytes::base64(node.child_value());
  } else if (format == "appended") {
    auto at = appendedAt(ctx, node, where);
    if (!at) return at.error();
    in = ctx.appendedBase64 ? EncodedBytes::base64(*at) : EncodedBytes::raw(*at);
  } else {
    return bad(where, "format='" + format + "' is not ascii, binary or appended");
  }
  auto bytes = detail::readPayload(*in, ctx.layout, count * detail::scalarBytes(type));
  if (!bytes) return within(where, bytes.error());
  return detail::toDoubles(*bytes, type, ctx.layout.bigEndian);
}

// `requiredComponents` (0: any) is checked before the data is read.
Result<PointArray> readDataArray(const Context& ctx, const pugi::xml_node& node, std::int64_t nodes,
                                 const std::string& where, int requiredComponents = 0) {
  PointArray array;
  array.name = node.attribute("Name").value();
  const std::string typeName = node.attribute("type").value();
  const auto type = detail::parseScalarType(typeName);
  if (!type) {
    return bad(where, "type='" + typeName + "' is not one of Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, " +
                          "UInt64, Float32, Float64");
  }
  auto components = parseComponents(node, where);
  if (!components) return components.error();
  array.components = *components;
  if (requiredComponents != 0 && array.components != requiredComponents) {
    return bad(where, "NumberOfComponents=" + std::to_string(array.components) + ", expected " +
                          std::to_string(requiredComponents));
  }
  // The decoded doubles are the largest buffer: bound them before anything is allocated.
  const auto maxValues = static_cast<std::uint64_t>(ctx.layout.maxBytes) / sizeof(double);
  const auto count = static_cast<std::uint64_t>(nodes);
  if (static_cast<std::uint64_t>(array.components) > maxValues / count) {
    return makeError(ErrorCode::LimitExceeded,
                     where + ": " + std::to_string(nodes) + " nodes × " + std::to_string(array.components) +
                         " components exceed the limit of " + std::to_string(ctx.layout.maxBytes) + " bytes");
  }
  auto values = readValues(ctx, node, *type, count * static_cast<std::uint64_t>(array.components), where);
  if (!values) return values.error();
  array.values = std::move(*values);
  return array;
}

std::string arrayWhere(const std::string& file, const pugi::xml_node& node) {
  return file + ": <DataArray Name='" + node.attribute("Name").value() + "'>";
}

Result<std::vector<glm::dvec3>> readPoints(const Context& ctx, const pugi::xml_node& piece, std::int64_t nodes) {
  const pugi::xml_node points = piece.child("Points");
  if (!points) return bad(ctx.file, "<Piece> has no <Points>: a structured grid needs its node coordinates");
  const pugi::xml_node node = points.child("DataArray");
  const std::string where = ctx.file + ": <Points><DataArray>";
  if (!node) return bad(where, "missing: <Points> holds no <DataArray>");
  auto array = readDataArray(ctx, node, nodes, where, 3);
  if (!array) return array.error();
  std::vector<glm::dvec3> coords(static_cast<std::size_t>(nodes));
  for (std::size_t n = 0; n < coords.size(); ++n) {
    coords[n] = {array->values[3 * n], array->values[3 * n + 1], array->values[3 * n + 2]};
  }
  return coords;
}

Result<std::vector<PointArray>> readPointData(const Context& ctx, const pugi::xml_node& piece, std::int64_t nodes) {
  std::vector<PointArray> arrays;
  for (const pugi::xml_node& node : piece.child("PointData").children("DataArray")) {
    const std::string where = arrayWhere(ctx.file, node);
    if (node.attribute("Name").empty()) return bad(where, "the Name attribute is missing");
    auto array = readDataArray(ctx, node, nodes, where);
    if (!array) return array.error();
    arrays.push_back(std::move(*array));
  }
  return arrays;
}

Result<Context> makeContext(const pugi::xml_node& root, const SplitFile& split, const std::string& file,
                            std::int64_t maxBytes) {
  Context ctx;
  ctx.file = file;
  auto layout = parseLayout(root, file, maxBytes);
  if (!layout) return layout.error();
  ctx.layout = *layout;
  ctx.hasAppended = split.hasAppended;
  ctx.appended = split.appended;
  if (split.hasAppended) {
    const pugi::xml_node node = root.child("AppendedData");
    if (!node) return bad(file, "<AppendedData> is not a child of <VTKFile>");
    const std::string encoding = node.attribute("encoding").value();
    if (encoding == "base64") {
      ctx.appendedBase64 = true;
    } else if (encoding != "raw") {
      return bad(file, "<AppendedData encoding='" + encoding + "'>: expected raw or base64");
    }
  }
  return ctx;
}

Result<pugi::xml_node> onlyPiece(const pugi::xml_node& grid, const std::string& file) {
  const auto pieces = std::distance(grid.children("Piece").begin(), grid.children("Piece").end());
  if (pieces != 1) {
    return bad(file, "<StructuredGrid> holds " + std::to_string(pieces) +
                         " <Piece> elements; exactly one piece per file is supported");
  }
  return grid.child("Piece");
}

}  // namespace

Result<StructuredGrid> readVts(const std::filesystem::path& path, const Options& options) {
  const std::string file = path.string();
  if (auto ok = checkFile(options.guard, path); !ok) return ok.error();
  auto text = slurp(path, options.maxBytes);
  if (!text) return text.error();
  auto split = splitAppended(*text, file);
  if (!split) return split.error();
  pugi::xml_document doc;
  if (auto ok = parseXml(doc, split->xml, file); !ok) return ok.error();
  auto root = vtkRoot(doc, file, "StructuredGrid");
  if (!root) return root.error();
  auto ctx = makeContext(*root, *split, file, options.maxBytes);
  if (!ctx) return ctx.error();

  const pugi::xml_node grid = root->child("StructuredGrid");
  if (!grid) return bad(file, "<VTKFile> holds no <StructuredGrid>");
  auto whole = parseExtent(grid, "WholeExtent", file + ": <StructuredGrid>");
  if (!whole) return whole.error();
  auto piece = onlyPiece(grid, file);
  if (!piece) return piece.error();
  auto extent = parseExtent(*piece, "Extent", file + ": <Piece>");
  if (!extent) return extent.error();
  for (std::size_t a = 0; a < 3; ++a) {
    if ((*extent)[2 * a] < (*whole)[2 * a] || (*extent)[2 * a + 1] > (*whole)[2 * a + 1]) {
      return bad(file, "<Piece Extent='" + std::string(piece->attribute("Extent").value()) +
                           "'> is not inside WholeExtent='" + grid.attribute("WholeExtent").value() + "'");
    }
  }
  const Dims dims{(*extent)[1] - (*extent)[0] + 1, (*extent)[3] - (*extent)[2] + 1, (*extent)[5] - (*extent)[4] + 1};
  // Coordinates as doubles are the least a piece needs; refuse 2D and oversized pieces up front.
  if (auto ok = validateDims(dims, sizeof(glm::dvec3), options.maxBytes, file + ": <Piece Extent>"); !ok) {
    return ok.error();
  }

  auto coords = readPoints(*ctx, *piece, dims.nodes());
  if (!coords) return coords.error();
  auto zone = Zone::create(path.stem().string(), dims, std::move(*coords));
  if (!zone) return within(file, zone.error());
  auto arrays = readPointData(*ctx, *piece, dims.nodes());
  if (!arrays) return arrays.error();
  // Zone has no empty state, so the grid is built in one piece.
  const auto& e = *extent;
  return StructuredGrid{{static_cast<int>(e[0]), static_cast<int>(e[1]), static_cast<int>(e[2]), static_cast<int>(e[3]),
                         static_cast<int>(e[4]), static_cast<int>(e[5])},
                        std::move(*zone),
                        std::move(*arrays)};
}

namespace {

// A collection's DataSet file: relative, inside the collection's folder.
Result<fs::path> pieceFile(const fs::path& collection, const std::string& name, const std::string& where) {
  const fs::path rel(name);
  if (name.empty()) return bad(where, "the file attribute is missing or empty");
  if (rel.is_absolute() || rel.has_root_path()) return bad(where, "the file must be a relative path");
  for (const auto& part : rel) {
    if (part == "..") {
      return bad(where, "the file leaves the " + collection.extension().string() + "'s folder ('..' is refused)");
    }
  }
  return collection.parent_path() / rel;
}

}  // namespace

Result<std::vector<PvdEntry>> readPvd(const std::filesystem::path& path) {
  const std::string file = path.string();
  // A collection is a short index; a large limit only guards against being handed a huge file.
  auto text = slurp(path, std::int64_t{256} << 20);
  if (!text) return text.error();
  pugi::xml_document doc;
  if (auto ok = parseXml(doc, *text, file); !ok) return ok.error();
  auto root = vtkRoot(doc, file, "Collection");
  if (!root) return root.error();
  const pugi::xml_node collection = root->child("Collection");
  if (!collection) return bad(file, "<VTKFile> holds no <Collection>");

  std::vector<PvdEntry> entries;
  for (const pugi::xml_node& node : collection.children("DataSet")) {
    const std::string name = node.attribute("file").value();
    const std::string where = file + ": <DataSet file='" + name + "'>";
    auto piece = pieceFile(path, name, where);
    if (!piece) return piece.error();
    PvdEntry entry;
    entry.file = std::move(*piece);
    if (const auto t = node.attribute("timestep"); !t.empty()) {
      const std::string s = t.value();
      if (!parseNumber(std::string_view(s), entry.time) || !std::isfinite(entry.time)) {
        return bad(where, "timestep='" + s + "' is not a finite number");
      }
    }
    if (const auto p = node.attribute("part"); !p.empty()) {
      const std::string s = p.value();
      if (!parseNumber(std::string_view(s), entry.part)) return bad(where, "part='" + s + "' is not an integer");
    }
    entries.push_back(std::move(entry));
  }
  if (entries.empty()) return bad(file, "<Collection> holds no <DataSet>");
  std::stable_sort(entries.begin(), entries.end(), [](const PvdEntry& a, const PvdEntry& b) {
    return a.time != b.time ? a.time < b.time : a.part < b.part;
  });
  return entries;
}

Result<std::vector<std::filesystem::path>> readVtm(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto text = slurp(path, std::int64_t{256} << 20);
  if (!text) return text.error();
  pugi::xml_document doc;
  if (auto ok = parseXml(doc, *text, file); !ok) return ok.error();
  auto root = vtkRoot(doc, file, "vtkMultiBlockDataSet");
  if (!root) return root.error();
  const pugi::xml_node top = root->child("vtkMultiBlockDataSet");
  if (!top) return bad(file, "<VTKFile> holds no <vtkMultiBlockDataSet>");
  std::vector<fs::path> pieces;
  // Depth first, in document order: the leaves are the zones.
  std::function<Result<void>(const pugi::xml_node&, int)> visit = [&](const pugi::xml_node& node,
                                                                      int depth) -> Result<void> {
    if (depth > 64) return bad(file, "<Block>s nested over 64 deep");
    for (const pugi::xml_node& child : node.children()) {
      const std::string_view tag = child.name();
      if (tag == "Block") {
        if (auto ok = visit(child, depth + 1); !ok) return ok;
      } else if (tag == "DataSet") {
        const std::string name = child.attribute("file").value();
        if (name.empty()) continue;  // an empty leaf (a block with no data from that writer)
        const std::string where = file + ": <DataSet file='" + name + "'>";
        auto piece = pieceFile(path, name, where);
        if (!piece) return piece.error();
        if (piece->extension() != ".vts") return bad(where, "only StructuredGrid pieces (.vts) are curvilinear zones");
        pieces.push_back(std::move(*piece));
      }
    }
    return {};
  };
  if (auto ok = visit(top, 0); !ok) return ok.error();
  if (pieces.empty()) return bad(file, "<vtkMultiBlockDataSet> holds no <DataSet> with a file");
  return pieces;
}

}  // namespace warpvis::grid::vtk
