#include <warpvis/catalog/Catalog.h>
#include <warpvis/grid/Plot3dMeta.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <optional>
#include <pugixml.hpp>
#include <set>
#include <sstream>

namespace warpvis::catalog {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxRawDescriptorBytes = std::uintmax_t{1} << 20;
constexpr std::uintmax_t kMaxCatalogFileBytes = std::uintmax_t{4} << 20;
constexpr std::uintmax_t kMaxPvdBytes = std::uintmax_t{16} << 20;

bool isControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

// Characters a name component may use: RFC 3986's unreserved set, so a name needs no escaping
// in a URL path or query.
bool isUnreserved(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '~' || c == '-';
}

bool isSafeComponent(std::string_view s) {
  return !s.empty() && s != "." && s != ".." && std::all_of(s.begin(), s.end(), isUnreserved);
}

// Component-wise prefix test on canonical paths ("/data2" is not inside "/data").
bool isInside(const fs::path& canonicalRoot, const fs::path& canonicalPath) {
  auto r = canonicalRoot.begin(), p = canonicalPath.begin();
  for (; r != canonicalRoot.end(); ++r, ++p) {
    if (r->empty()) continue;  // a trailing separator of the root
    if (p == canonicalPath.end() || *r != *p) return false;
  }
  return true;
}

// A file seen inside the root when it was scanned or named, as it resolves now. The message
// names the file only, never where a link points. A file that is not there is NotFound, or
// passes when `missingIsFine` (a reader then says it cannot read it, naming it as usual).
Result<void> stillInside(const fs::path& canonicalRoot, const fs::path& file, bool missingIsFine = false) {
  std::error_code ec;
  const fs::path now = fs::canonical(file, ec);
  if (ec) {
    if (missingIsFine) return {};
    return makeError(ErrorCode::NotFound, file.filename().string() + " is gone since the data root was scanned");
  }
  if (!isInside(canonicalRoot, now)) {
    return makeError(ErrorCode::InvalidArgument,
                     file.filename().string() + " now resolves outside the data root (a link out of it); refused");
  }
  return {};
}

bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return s;
}

std::string inQuotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

Result<std::string> readSmallFile(const fs::path& path, std::uintmax_t maxBytes) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return makeError(ErrorCode::NotFound, path.string() + ": " + ec.message());
  if (size > maxBytes) {
    return makeError(ErrorCode::LimitExceeded, path.string() + ": " + std::to_string(size) +
                                                   " bytes is more than the limit of " + std::to_string(maxBytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(ErrorCode::NotFound, path.string() + ": cannot be opened");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text;
}

// A PLOT3D grid by the naming conventions of the data we know: `Sxyz.bin` with `Sq.bin`, or
// `S.xyz` / `S.x` / `S.g` with `S.q`; the function file follows the same pattern with f.
struct Plot3dNames {
  std::string stem;  // S
  std::string q, function;
};

std::optional<Plot3dNames> plot3dNames(const std::string& fileName) {
  const std::string l = lower(fileName);
  if (endsWith(l, "xyz.bin")) {
    const std::string stem = fileName.substr(0, fileName.size() - 7);
    return Plot3dNames{stem, stem + "q.bin", stem + "f.bin"};
  }
  for (std::string_view ext : {".xyz", ".x", ".g"}) {
    if (endsWith(l, ext)) {
      const std::string stem = fileName.substr(0, fileName.size() - ext.size());
      return Plot3dNames{stem, stem + ".q", stem + ".f"};
    }
  }
  return std::nullopt;
}

bool isRegularFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

// The q / function files beside a PLOT3D grid, when present and (after symlinks) inside root.
void attachPlot3dFiles(const fs::path& grid, const Plot3dNames& names, const fs::path& root,
                       dataset::OpenOptions& open) {
  const fs::path dir = grid.parent_path();
  std::error_code ec;
  if (const fs::path q = dir / names.q; isRegularFile(q)) {
    const fs::path c = fs::canonical(q, ec);
    if (!ec && isInside(root, c)) open.q = c;
  }
  if (const fs::path f = dir / names.function; isRegularFile(f)) {
    const fs::path c = fs::canonical(f, ec);
    if (!ec && isInside(root, c)) open.function = c;
  }
}

// The name scan gives a file: its relative path without the extension ("" when it is not one
// of the listed kinds).
std::string stripExtension(const std::string& fileName) {
  const std::string l = lower(fileName);
  if (endsWith(l, ".cgns.gz")) return fileName.substr(0, fileName.size() - 8);
  if (auto p = plot3dNames(fileName); p && !p->stem.empty()) return p->stem;
  const auto dot = fileName.rfind('.');
  return dot == std::string::npos || dot == 0 ? fileName : fileName.substr(0, dot);
}

std::string joinName(const std::string& dir, const std::string& leaf) {
  return dir.empty() ? leaf : dir + "/" + leaf;
}

bool isRawDescriptor(const fs::path& path) {
  auto text = readSmallFile(path, kMaxRawDescriptorBytes);
  if (!text) return false;
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return false;
  const auto f = j.find("format");
  return f != j.end() && f->is_string() && f->get<std::string>() == "warpvis-raw";
}

// The canonical paths of a .pvd's or .vtm's DataSet files, resolved against its folder.
Result<std::vector<fs::path>> pvdPieces(const fs::path& pvd) {
  auto text = readSmallFile(pvd, kMaxPvdBytes);
  if (!text) return text.error();
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text->data(), text->size());
  if (!parsed) {
    return makeError(ErrorCode::BadData, pvd.string() + ": not XML (" + parsed.description() + " at byte " +
                                             std::to_string(parsed.offset) + ")");
  }
  std::vector<fs::path> pieces;
  for (const pugi::xpath_node& n : doc.select_nodes("//DataSet[@file]")) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(pvd.parent_path() / n.node().attribute("file").value(), ec);
    if (!ec) pieces.push_back(p);
  }
  return pieces;
}

struct Candidate {
  std::string baseName;  // relative path without extension
  std::string fullName;  // relative path with extension, for collisions
  bool vts = false;      // a candidate piece of a .pvd
  Entry entry;
};

// Numbered .vts pieces of one dataset in one folder (NAME_0.vts, NAME_1.vts, …, numbers from 0
// or 1 without gaps, at least two), as solvers write one per block or rank: one candidate NAME
// whose zones are the pieces in number order. Other candidates pass through.
std::vector<Candidate> groupNumberedPieces(std::vector<Candidate> in) {
  struct Group {
    std::map<long, std::size_t> byNumber;  // piece number → candidate index
  };
  std::map<std::string, Group> groups;  // by base name without "_N"
  auto split = [](const std::string& base) -> std::optional<std::pair<std::string, long>> {
    const std::size_t u = base.rfind('_');
    if (u == std::string::npos || u + 1 >= base.size() || base.size() - u > 7) return std::nullopt;
    for (std::size_t i = u + 1; i < base.size(); ++i)
      if (!std::isdigit(static_cast<unsigned char>(base[i]))) return std::nullopt;
    return std::make_pair(base.substr(0, u), std::stol(base.substr(u + 1)));
  };
  for (std::size_t n = 0; n < in.size(); ++n) {
    if (!in[n].vts) continue;
    if (auto parts = split(in[n].baseName)) groups[parts->first].byNumber[parts->second] = n;
  }
  std::vector<bool> grouped(in.size(), false);
  std::vector<Candidate> out;
  for (auto& [name, g] : groups) {
    const long first = g.byNumber.begin()->first;
    const bool contiguous = g.byNumber.rbegin()->first - first + 1 == long(g.byNumber.size());
    if (g.byNumber.size() < 2 || first > 1 || !contiguous) continue;
    Candidate c = in[g.byNumber.begin()->second];
    c.baseName = name;
    c.fullName = name + "_*.vts";
    c.vts = false;
    for (auto it = std::next(g.byNumber.begin()); it != g.byNumber.end(); ++it) {
      c.entry.open.pieces.push_back(in[it->second].entry.path);
    }
    for (const auto& [number, index] : g.byNumber) grouped[index] = true;
    out.push_back(std::move(c));
  }
  for (std::size_t n = 0; n < in.size(); ++n)
    if (!grouped[n]) out.push_back(std::move(in[n]));
  return out;
}

class Scanner {
 public:
  Scanner(fs::path root, const CatalogOptions& options) : mRoot(std::move(root)), mOptions(options) {}

  void walk(const fs::path& dir, const std::string& rel, int depth) {
    std::error_code ec;
    std::vector<fs::directory_entry> children;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) children.push_back(*it);
    if (ec) {
      mNotes.push_back("skipped folder " + inQuotes(rel.empty() ? "." : rel) + ": " + ec.message());
      return;
    }
    // Sorted, so that names, notes and where maxEntries stops do not depend on the file system.
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a.path().filename() < b.path().filename(); });
    for (const fs::directory_entry& child : children) {
      if (mFull) return;
      const std::string leaf = child.path().filename().string();
      const std::string relChild = joinName(rel, leaf);
      if (leaf.empty() || leaf[0] == '.') continue;  // hidden: editors' and tools' files, not data
      const fs::path canon = fs::canonical(child.path(), ec);
      if (ec) {
        mNotes.push_back("skipped " + inQuotes(relChild) + ": " + ec.message());  // e.g. a dangling symlink
        continue;
      }
      if (!isInside(mRoot, canon)) {
        mNotes.push_back("skipped " + inQuotes(relChild) + ": it resolves to " + canon.string() +
                         ", outside the data root");
        continue;
      }
      if (fs::is_directory(canon, ec)) {
        if (!isSafeComponent(leaf)) {
          mNotes.push_back("skipped folder " + inQuotes(relChild) +
                           ": its name has characters outside [A-Za-z0-9._~-]");
        } else if (depth >= mOptions.maxDepth) {
          mNotes.push_back("skipped folder " + inQuotes(relChild) + ": deeper than maxDepth " +
                           std::to_string(mOptions.maxDepth));
        } else if (mVisited.insert(canon).second) {  // a symlink back up the tree is walked once
          walk(child.path(), relChild, depth + 1);
        }
        continue;
      }
      if (fs::is_regular_file(canon, ec)) consider(child.path(), canon, rel, leaf);
    }
  }

  std::vector<Candidate> candidates;
  std::set<fs::path> pieces;  // canonical paths named by the listed .pvd and .vtm files
  std::vector<std::string>& notes() { return mNotes; }

 private:
  void consider(const fs::path& path, const fs::path& canon, const std::string& rel, const std::string& leaf) {
    const std::string l = lower(leaf);
    const std::string relFile = joinName(rel, leaf);
    Entry e;
    e.path = canon;
    bool vts = false;
    if (endsWith(l, ".cgns") || endsWith(l, ".cgns.gz")) {
      // listed as is: libcgns reads the header when the dataset is opened
    } else if (endsWith(l, ".vts")) {
      vts = true;
    } else if (endsWith(l, ".pvd") || endsWith(l, ".vtm")) {
      auto p = pvdPieces(canon);
      if (!p) {
        mNotes.push_back("skipped " + inQuotes(relFile) + ": " + p.error().message);
        return;
      }
      pieces.insert(p->begin(), p->end());
    } else if (endsWith(l, ".p3d")) {
      auto meta = grid::plot3d::readMeta(canon);
      if (!meta) {
        mNotes.push_back("skipped " + inQuotes(relFile) + ": " + meta.error().message);
        return;
      }
      for (const auto& step : meta->steps) {
        for (const fs::path* f :
             {&step.grid, step.solution ? &*step.solution : nullptr, step.function ? &*step.function : nullptr}) {
          std::error_code ec;
          if (f && !isInside(mRoot, fs::canonical(*f, ec))) {
            mNotes.push_back("skipped " + inQuotes(relFile) + ": it names " + f->string() + ", outside the data root");
            return;
          }
        }
      }
    } else if (endsWith(l, ".json")) {
      if (leaf == kCatalogFileName || !isRawDescriptor(canon)) return;  // other JSON is not data
    } else if (auto names = plot3dNames(leaf)) {
      attachPlot3dFiles(path, *names, mRoot, e.open);
      if (!e.open.q) return;  // a bare grid without its solution: see the header
    } else {
      return;
    }
    if (dataset::classifyGridFile(leaf) == dataset::GridFormat::Plot3d && !e.open.q) return;  // e.g. "A.VTS"
    if (!isSafeComponent(leaf)) {
      mNotes.push_back("skipped " + inQuotes(relFile) + ": its name has characters outside [A-Za-z0-9._~-]");
      return;
    }
    if (candidates.size() >= mOptions.maxEntries) {
      mNotes.push_back("stopped at maxEntries " + std::to_string(mOptions.maxEntries) + " before " + inQuotes(relFile));
      mFull = true;
      return;
    }
    candidates.push_back(Candidate{joinName(rel, stripExtension(leaf)), relFile, vts, std::move(e)});
  }

  fs::path mRoot;
  const CatalogOptions& mOptions;
  std::vector<std::string> mNotes;
  std::set<fs::path> mVisited;
  bool mFull = false;
};

// Line and column (1-based) of byte offset `byte` in `text`.
std::string position(const std::string& text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

Result<std::vector<Entry>> readCatalogFile(const fs::path& root, const fs::path& file, const CatalogOptions& options) {
  auto text = readSmallFile(file, kMaxCatalogFileBytes);
  if (!text) return text.error();
  const std::string where = file.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is one past the character that stopped the parser.
    const std::size_t at = e.byte > 0 ? e.byte - 1 : 0;
    return makeError(ErrorCode::BadData, where + ": invalid JSON at byte " + std::to_string(at) + " (" +
                                             position(*text, at) + "): " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // A number out of range (1e999) throws out_of_range, not parse_error: it ended the daemon
    // (found by the catalog fuzzer's sibling on the descriptors).
    return makeError(ErrorCode::BadData, where + ": invalid JSON: " + e.what());
  }
  if (!j.is_object()) return makeError(ErrorCode::BadData, where + ": expected an object {\"datasets\": [...]}");
  for (const auto& [key, value] : j.items()) {
    if (key != "datasets") {
      return makeError(ErrorCode::BadData, where + ": unknown key " + inQuotes(key) + " (expected \"datasets\")");
    }
  }
  const auto list = j.find("datasets");
  if (list == j.end() || !list->is_array()) {
    return makeError(ErrorCode::BadData, where + ": \"datasets\" must be an array of entries");
  }
  if (list->size() > options.maxEntries) {
    return makeError(ErrorCode::LimitExceeded, where + ": " + std::to_string(list->size()) +
                                                   " datasets is more than maxEntries " +
                                                   std::to_string(options.maxEntries));
  }
  std::vector<Entry> entries;
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const nlohmann::json& item = (*list)[i];
    std::string at = where + ": datasets[" + std::to_string(i) + "]";
    if (!item.is_object()) return makeError(ErrorCode::BadData, at + " must be an object");
    if (const auto n = item.find("name"); n != item.end() && n->is_string())
      at += " (" + inQuotes(n->get<std::string>()) + ")";
    static const std::set<std::string> kKeys = {"name", "file", "q", "function", "description", "scene"};
    for (const auto& [key, value] : item.items()) {
      if (!kKeys.count(key)) {
        return makeError(ErrorCode::BadData, at + ": unknown key " + inQuotes(key) +
                                                 " (known: name, file, q, function, description, scene)");
      }
      if (key != "scene" && !value.is_string())
        return makeError(ErrorCode::BadData, at + ": " + inQuotes(key) + " must be a string");
    }
    for (const char* required : {"name", "file"}) {
      if (!item.contains(required))
        return makeError(ErrorCode::BadData, at + ": " + inQuotes(required) + " is missing");
    }
    Entry e;
    e.name = item["name"].get<std::string>();
    if (auto ok = checkName(e.name); !ok) return makeError(ErrorCode::InvalidArgument, at + ": " + ok.error().message);
    if (auto [it, inserted] = seen.emplace(e.name, i); !inserted) {
      return makeError(
          ErrorCode::InvalidArgument,
          at + ": the name " + inQuotes(e.name) + " is already used by datasets[" + std::to_string(it->second) + "]");
    }
    // Each named file: inside the root after symlinks, and present.
    auto resolve = [&](const char* key) -> Result<fs::path> {
      const std::string rel = item[key].get<std::string>();
      auto p = resolveInsideRoot(root, rel);
      if (!p) return makeError(p.error().code, at + ": " + key + " " + inQuotes(rel) + ": " + p.error().message);
      if (!isRegularFile(*p)) {
        return makeError(ErrorCode::NotFound,
                         at + ": " + key + " " + inQuotes(rel) + " does not exist under " + root.string());
      }
      return p;
    };
    auto path = resolve("file");
    if (!path) return path.error();
    e.path = std::move(*path);
    for (const char* key : {"q", "function"}) {
      if (!item.contains(key)) continue;
      if (dataset::classifyGridFile(e.path) != dataset::GridFormat::Plot3d) {
        return makeError(ErrorCode::InvalidArgument, at + ": " + inQuotes(key) +
                                                         " applies to a bare PLOT3D grid only; " +
                                                         e.path.filename().string() + " is " +
                                                         dataset::toString(dataset::classifyGridFile(e.path)));
      }
      auto p = resolve(key);
      if (!p) return p.error();
      (std::string_view(key) == "q" ? e.open.q : e.open.function) = std::move(*p);
    }
    if (item.contains("description")) e.description = item["description"].get<std::string>();
    if (item.contains("scene")) {
      e.defaultScene = item["scene"];
      if (!e.defaultScene.is_null() && !e.defaultScene.is_object()) {
        return makeError(ErrorCode::BadData, at + ": \"scene\" must be an object or null");
      }
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace

Result<void> checkName(std::string_view name) {
  if (name.empty()) return makeError(ErrorCode::InvalidArgument, "dataset name is empty");
  std::size_t start = 0;
  for (;;) {
    const std::size_t slash = name.find('/', start);
    const std::string_view part = name.substr(start, slash == std::string_view::npos ? slash : slash - start);
    if (!isSafeComponent(part)) {
      return makeError(ErrorCode::InvalidArgument,
                       "dataset name " + inQuotes(name) +
                           ": each '/'-separated part must be non-empty, not \".\" or \"..\", and use only "
                           "[A-Za-z0-9._~-]");
    }
    if (slash == std::string_view::npos) return {};
    start = slash + 1;
  }
}

Result<fs::path> resolveInsideRoot(const fs::path& root, std::string_view relative) {
  for (char c : relative) {
    if (c == '\0' || isControl(c)) {
      return makeError(ErrorCode::InvalidArgument, "path holds a NUL or control character");
    }
  }
  const fs::path rel{std::string(relative)};
  if (rel.is_absolute() || rel.has_root_name() || rel.has_root_directory()) {
    return makeError(ErrorCode::InvalidArgument,
                     "path " + inQuotes(relative) + " is absolute; expected one relative to the data root");
  }
  std::error_code ec;
  const fs::path canonRoot = fs::canonical(root, ec);
  if (ec) return makeError(ErrorCode::NotFound, "data root " + root.string() + ": " + ec.message());
  // weakly_canonical resolves the symlinks of the part that exists and folds ".." lexically in
  // the rest, so "a/../../x" and a link to /etc both end up outside and are refused.
  const fs::path candidate = fs::weakly_canonical(canonRoot / rel, ec);
  if (ec) return makeError(ErrorCode::InvalidArgument, "path " + inQuotes(relative) + ": " + ec.message());
  if (!isInside(canonRoot, candidate)) {
    return makeError(ErrorCode::InvalidArgument, "path " + inQuotes(relative) + " leads outside the data root");
  }
  return candidate;
}

void Catalog::index() {
  std::sort(mEntries.begin(), mEntries.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
  mByName.clear();
  for (std::size_t i = 0; i < mEntries.size(); ++i) mByName.emplace(mEntries[i].name, i);
}

Result<Catalog> Catalog::scan(const fs::path& root, const CatalogOptions& options) {
  std::error_code ec;
  const fs::path canonRoot = fs::canonical(root, ec);
  if (ec || !fs::is_directory(canonRoot, ec)) {
    return makeError(ErrorCode::NotFound,
                     "data root " + root.string() + " is not a folder" + (ec ? ": " + ec.message() : std::string()));
  }
  Catalog c;
  c.mRoot = canonRoot;
  if (const fs::path file = canonRoot / kCatalogFileName; fs::exists(file, ec)) {
    auto entries = readCatalogFile(canonRoot, file, options);
    if (!entries) return entries.error();
    c.mEntries = std::move(*entries);
    c.index();
    return c;
  }

  Scanner s(canonRoot, options);
  s.walk(canonRoot, "", 0);
  std::vector<Candidate> kept;
  for (Candidate& cand : s.candidates) {
    if (cand.vts && s.pieces.count(cand.entry.path)) {
      continue;  // a piece of a listed .pvd
    }
    kept.push_back(std::move(cand));
  }
  kept = groupNumberedPieces(std::move(kept));
  std::map<std::string, int> uses;
  for (const Candidate& cand : kept) ++uses[cand.baseName];
  std::set<std::string> names;
  for (Candidate& cand : kept) {
    cand.entry.name = uses[cand.baseName] > 1 ? cand.fullName : cand.baseName;
    if (!names.insert(cand.entry.name).second) {
      s.notes().push_back("skipped " + inQuotes(cand.fullName) + ": its name " + inQuotes(cand.entry.name) +
                          " is taken by another file");
      continue;
    }
    c.mEntries.push_back(std::move(cand.entry));
  }
  c.mNotes = std::move(s.notes());
  c.index();
  return c;
}

Result<Catalog> Catalog::single(const fs::path& file, std::string name) {
  std::error_code ec;
  const fs::path canon = fs::canonical(file, ec);
  if (ec || !fs::is_regular_file(canon, ec)) {
    return makeError(ErrorCode::NotFound,
                     "dataset " + file.string() + " is not a file" + (ec ? ": " + ec.message() : std::string()));
  }
  Catalog c;
  c.mRoot = canon.parent_path();
  Entry e;
  e.path = canon;
  const std::string leaf = file.filename().string();
  if (dataset::classifyGridFile(canon) == dataset::GridFormat::Plot3d) {
    if (auto names = plot3dNames(leaf)) attachPlot3dFiles(file, *names, c.mRoot, e.open);
  }
  if (name.empty()) {
    // No other entry to collide with, so characters a name may not use become '-'.
    name = stripExtension(leaf);
    for (char& ch : name) {
      if (!isUnreserved(ch)) ch = '-';
    }
    if (name == "." || name == "..") name = "dataset";
  }
  if (auto ok = checkName(name); !ok) return ok.error();
  e.name = std::move(name);
  c.mEntries.push_back(std::move(e));
  c.index();
  return c;
}

grid::FileGuard Catalog::guard() const {
  return [root = mRoot](const fs::path& file) { return stillInside(root, file, /*missingIsFine=*/true); };
}

Result<const Entry*> Catalog::find(std::string_view name) const {
  for (char ch : name) {
    if (ch == '\0' || isControl(ch) || ch == '\\') {
      return makeError(ErrorCode::InvalidArgument, "dataset name holds a NUL, control character or backslash");
    }
  }
  if (name.empty() || name.front() == '/') {
    return makeError(ErrorCode::InvalidArgument, "dataset name " + inQuotes(name) + " is empty or absolute");
  }
  // ".." as a whole component; "a..b" is an ordinary name.
  const std::string wrapped = "/" + std::string(name) + "/";
  if (wrapped.find("/../") != std::string::npos) {
    return makeError(ErrorCode::InvalidArgument, "dataset name " + inQuotes(name) + " holds \"..\"");
  }
  if (auto it = mByName.find(name); it != mByName.end()) {
    // The scan saw the files inside the root; a file swapped for a link since then must not be
    // followed out of it (issue 18). Checked again at every find, which is every open.
    const Entry& e = mEntries[it->second];
    std::vector<const fs::path*> files{&e.path};
    if (e.open.q) files.push_back(&*e.open.q);
    if (e.open.function) files.push_back(&*e.open.function);
    for (const fs::path& piece : e.open.pieces) files.push_back(&piece);
    for (const fs::path* f : files) {
      if (auto ok = stillInside(mRoot, *f); !ok) {
        return makeError(ok.error().code, "dataset " + inQuotes(name) + ": " + ok.error().message);
      }
    }
    return &e;
  }
  std::string list;
  for (std::size_t i = 0; i < mEntries.size() && i < 10; ++i) list += (i ? ", " : "") + mEntries[i].name;
  if (mEntries.size() > 10) list += ", … (" + std::to_string(mEntries.size() - 10) + " more)";
  return makeError(ErrorCode::NotFound,
                   "no dataset " + inQuotes(name) + "; available: " + (list.empty() ? "none" : list));
}

}  // namespace warpvis::catalog
