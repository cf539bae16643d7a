// Client → daemon requests: strict parsing and the matching serialiser.

#include <warpvis/protocol/Protocol.h>

#include "JsonReader.h"

namespace warpvis::protocol {

using detail::FieldError;
using detail::ObjectReader;
using nlohmann::json;

namespace {

constexpr std::int64_t kMaxId = (std::int64_t{1} << 53) - 1;  // exact in JavaScript numbers

template <class T>
struct TypeTag {};

Hello readBody(ObjectReader& r, TypeTag<Hello>) {
  Hello h;
  if (auto v = r.integer("version", 0, 1'000'000)) h.version = static_cast<int>(*v);
  if (auto v = r.string("client")) h.client = *v;
  return h;
}

ListDatasets readBody(ObjectReader&, TypeTag<ListDatasets>) {
  return {};
}

Open readBody(ObjectReader& r, TypeTag<Open>) {
  Open o;
  auto name = r.string("dataset");
  if (!name || name->empty()) ObjectReader::fail(r.path("dataset"), "required: the dataset's name");
  o.dataset = *name;
  o.field = r.string("field");
  o.warpVoxels = r.integer("warp_voxels", 8, std::int64_t{1} << 40);
  o.warpMethod = r.string("warp_method");
  return o;
}

Quality readQuality(const json& j) {
  ObjectReader r(j, "scene.quality");
  Quality q;
  q.format = r.string("format");
  if (auto v = r.integer("jpeg_quality", 1, 100)) q.jpegQuality = static_cast<int>(*v);
  q.subsampling = r.string("subsampling");
  if (auto v = r.integer("bitrate_kbps", 0, 200000)) q.bitrateKbps = static_cast<int>(*v);
  if (auto v = r.integer("crf", 0, 63)) q.crf = static_cast<int>(*v);
  q.still = r.string("still");
  if (auto v = r.integer("still_quality", 1, 100)) q.stillQuality = static_cast<int>(*v);
  r.finish();
  return q;
}

SceneUpdate readBody(ObjectReader& r, TypeTag<SceneUpdate>) {
  SceneUpdate s;
  s.field = r.string("field");
  if (const json* zones = r.raw("zones")) {
    if (!zones->is_array() || zones->size() > 4096) {
      ObjectReader::fail(r.path("zones"), "expected an array of at most 4096 zone indices ([]: all zones)");
    }
    std::vector<std::int64_t> list;
    for (const json& z : *zones) list.push_back(ObjectReader::integerValue(z, r.path("zones") + "[]", 0, 1 << 30));
    s.zones = std::move(list);
  }
  s.step = r.integer("step", 0, std::int64_t{1} << 31);
  s.camera = r.object("camera");
  s.view = r.numbers<2>("view");
  if (auto v = r.boolean("fit")) s.fit = *v;
  s.transfer = r.object("transfer");
  s.size = r.integers<2>("size", 1, 1 << 20);
  s.mode = r.string("mode");
  s.filter = r.string("filter");
  s.scalarPrecision = r.string("scalar_precision");
  s.sampleDistance = r.number("sample_distance");
  s.opacityUnitDistance = r.number("opacity_unit_distance");
  s.slices = r.integer("slices", 1, 1 << 20);
  s.resampled = r.integer("resampled", 2, 1 << 14);
  if (const json* bg = r.raw("background")) {
    if (bg->is_object()) {
      ObjectReader b(*bg, r.path("background"));
      const auto bottom = b.numbers<3>("bottom");
      const auto top = b.numbers<3>("top");
      if (!bottom || !top) {
        ObjectReader::fail(r.path("background"), "a gradient needs \"bottom\" and \"top\", each [r, g, b]");
      }
      b.finish();
      s.background = Background{*bottom, *top};
    } else {
      s.background = Background{*r.numbers<3>("background"), std::nullopt};
    }
  }
  if (const json* surfaces = r.raw("surfaces")) {
    // The daemon reads each text (naming the one that is wrong); here only its shape.
    if (!surfaces->is_array() || surfaces->size() > 64) {
      ObjectReader::fail(r.path("surfaces"), "expected an array of surface texts such as \"k=0\" ([]: none)");
    }
    std::vector<std::string> texts;
    for (const json& t : *surfaces) {
      if (!t.is_string() || t.get<std::string>().size() > 128) {
        ObjectReader::fail(r.path("surfaces") + "[" + std::to_string(texts.size()) + "]",
                           "expected a surface text of at most 128 characters (boundary, i=N, j=N, k=N)");
      }
      texts.push_back(t.get<std::string>());
    }
    s.surfaces = std::move(texts);
  }
  s.outline = r.boolean("outline");
  s.shading = r.boolean("shading");
  s.scalarBar = r.boolean("scalar_bar");
  if (auto q = r.object("quality")) s.quality = readQuality(*q);
  s.follow = r.boolean("follow");
  return s;
}

// A live dataset's name: what follows "live/", one path segment of [A-Za-z0-9._-].
std::string readLiveName(ObjectReader& r) {
  auto name = r.string("dataset");
  if (!name || name->empty()) ObjectReader::fail(r.path("dataset"), "required: the live dataset's name");
  if (name->size() > 128) ObjectReader::fail(r.path("dataset"), "longer than 128 characters");
  for (char c : *name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!ok) ObjectReader::fail(r.path("dataset"), "'" + *name + "': use letters, digits, '.', '_' and '-' only");
  }
  if (*name == "." || *name == "..") ObjectReader::fail(r.path("dataset"), "'" + *name + "' is not a name");
  return *name;
}

PublishGrid readBody(ObjectReader& r, TypeTag<PublishGrid>) {
  PublishGrid g;
  g.dataset = readLiveName(r);
  const json* zones = r.raw("zones");
  if (!zones || !zones->is_array() || zones->empty() || zones->size() > 4096) {
    ObjectReader::fail(r.path("zones"), "required: an array of 1..4096 zones");
  }
  for (const json& z : *zones) {
    ObjectReader zr(z, r.path("zones") + "[]");
    PublishZone pz;
    pz.name = zr.string("name").value_or("zone" + std::to_string(g.zones.size() + 1));
    auto dims = zr.integers<3>("dims", 2, std::int64_t{1} << 20);
    if (!dims) ObjectReader::fail(zr.path("dims"), "required: [ni, nj, nk], each at least 2");
    pz.dims = *dims;
    zr.finish();
    g.zones.push_back(std::move(pz));
  }
  if (auto c = r.string("coords")) {
    if (*c != "float64" && *c != "float32")
      ObjectReader::fail(r.path("coords"), "'" + *c + "' is not float64 or float32");
    g.coords = *c;
  }
  g.ranks = r.integer("ranks", 1, 1 << 16);
  g.rank = r.integer("rank", 0, (1 << 16) - 1);
  if (g.rank.has_value() != g.ranks.has_value()) {
    ObjectReader::fail(r.path(g.rank ? "ranks" : "rank"), "required with '" + std::string(g.rank ? "rank" : "ranks") +
                                                              "': a parallel publisher gives both");
  }
  if (g.rank && *g.rank >= *g.ranks) {
    ObjectReader::fail(r.path("rank"), std::to_string(*g.rank) + " is not below ranks " + std::to_string(*g.ranks));
  }
  return g;
}

PublishStep readBody(ObjectReader& r, TypeTag<PublishStep>) {
  PublishStep s;
  s.dataset = readLiveName(r);
  auto t = r.number("time");
  if (!t) ObjectReader::fail(r.path("time"), "required: the step's time");
  s.time = *t;
  auto f = r.string("field");
  if (!f || f->empty()) ObjectReader::fail(r.path("field"), "required: the field's name");
  s.field = *f;
  s.rank = r.integer("rank", 0, (1 << 16) - 1);
  return s;
}

Play readBody(ObjectReader& r, TypeTag<Play>) {
  Play p;
  if (auto v = r.number("fps")) {
    if (*v <= 0.0 || *v > 240.0) ObjectReader::fail(r.path("fps"), std::to_string(*v) + " is outside (0, 240]");
    p.fps = *v;
  }
  p.first = r.integer("first", 0, std::int64_t{1} << 31);
  p.last = r.integer("last", 0, std::int64_t{1} << 31);
  if (auto v = r.integer("stride", 1, 1 << 20)) p.stride = *v;
  if (auto v = r.boolean("loop")) p.loop = *v;
  return p;
}

Pause readBody(ObjectReader&, TypeTag<Pause>) {
  return {};
}
StatsRequest readBody(ObjectReader&, TypeTag<StatsRequest>) {
  return {};
}
KeyframeRequest readBody(ObjectReader&, TypeTag<KeyframeRequest>) {
  return {};
}

HistogramRequest readBody(ObjectReader& r, TypeTag<HistogramRequest>) {
  HistogramRequest h;
  h.field = r.string("field");
  h.step = r.integer("step", 0, std::int64_t{1} << 31);
  if (auto v = r.integer("bins", 1, 4096)) h.bins = *v;
  if (auto v = r.boolean("log")) h.log = *v;
  return h;
}

struct TypeEntry {
  const char* name;
  RequestBody (*read)(ObjectReader&);
};

template <class T>
RequestBody readAs(ObjectReader& r) {
  return readBody(r, TypeTag<T>{});
}

// The order matches RequestBody's alternatives, so typeName() can index by variant index.
const TypeEntry kTypes[] = {
    {"hello", readAs<Hello>},
    {"list_datasets", readAs<ListDatasets>},
    {"open", readAs<Open>},
    {"scene", readAs<SceneUpdate>},
    {"play", readAs<Play>},
    {"pause", readAs<Pause>},
    {"stats", readAs<StatsRequest>},
    {"histogram", readAs<HistogramRequest>},
    {"publish_grid", readAs<PublishGrid>},
    {"publish_step", readAs<PublishStep>},
    {"keyframe", readAs<KeyframeRequest>},
};
static_assert(std::size(kTypes) == std::variant_size_v<RequestBody>);

}  // namespace

const char* typeName(const RequestBody& body) {
  return kTypes[body.index()].name;
}

const std::vector<std::string>& requestTypes() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const TypeEntry& t : kTypes) v.emplace_back(t.name);
    return v;
  }();
  return names;
}

bool jsonNestingOver(std::string_view text, int maxDepth) {
  int depth = 0;
  bool inString = false, escaped = false;
  for (const char c : text) {
    if (inString) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        inString = false;
      }
    } else if (c == '"') {
      inString = true;
    } else if (c == '{' || c == '[') {
      if (++depth > maxDepth) return true;
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return false;
}

std::variant<Request, ParseFailure> parseRequest(std::string_view text, std::size_t maxBytes) {
  if (text.size() > maxBytes) {
    return ParseFailure{std::nullopt,
                        {ErrorCode::LimitExceeded, "message of " + std::to_string(text.size()) +
                                                       " bytes is over the limit of " + std::to_string(maxBytes)}};
  }
  if (jsonNestingOver(text, kMaxJsonDepth)) {
    return ParseFailure{
        std::nullopt,
        {ErrorCode::BadMessage, "message nests deeper than " + std::to_string(kMaxJsonDepth) + " levels"}};
  }
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return ParseFailure{std::nullopt, {ErrorCode::BadMessage, "message is not valid JSON"}};
  if (!j.is_object()) return ParseFailure{std::nullopt, {ErrorCode::BadMessage, "message is not a JSON object"}};

  std::optional<std::int64_t> id;
  try {
    ObjectReader r(j, "message");
    id = r.integer("id", 0, kMaxId);
  } catch (const FieldError& e) {
    return ParseFailure{std::nullopt, {ErrorCode::BadMessage, e.what()}};
  }
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) {
    return ParseFailure{id, {ErrorCode::BadMessage, "message.type: required, a string"}};
  }
  const std::string name = type->get<std::string>();
  for (const TypeEntry& t : kTypes) {
    if (name != t.name) continue;
    try {
      ObjectReader r(j, name);
      RequestBody body = t.read(r);
      r.finish({"type", "id"});
      return Request{id, std::move(body)};
    } catch (const FieldError& e) {
      return ParseFailure{id, {ErrorCode::BadMessage, e.what()}};
    } catch (const json::exception& e) {
      return ParseFailure{id, {ErrorCode::BadMessage, name + ": " + e.what()}};
    }
  }
  return ParseFailure{id,
                      {ErrorCode::UnknownType,
                       "unknown message type '" + name + "' (protocol version " + std::to_string(kVersion) + ")"}};
}

namespace {

template <class T>
void put(json& j, const char* key, const std::optional<T>& v) {
  if (v) j[key] = *v;
}

json bodyJson(const Hello& h) {
  return {{"version", h.version}, {"client", h.client}};
}
json bodyJson(const ListDatasets&) {
  return json::object();
}
json bodyJson(const Open& o) {
  json j{{"dataset", o.dataset}};
  put(j, "field", o.field);
  put(j, "warp_voxels", o.warpVoxels);
  put(j, "warp_method", o.warpMethod);
  return j;
}
json bodyJson(const SceneUpdate& s) {
  json j = json::object();
  put(j, "field", s.field);
  put(j, "zones", s.zones);
  put(j, "step", s.step);
  put(j, "camera", s.camera);
  put(j, "view", s.view);
  if (s.fit) j["fit"] = true;
  put(j, "transfer", s.transfer);
  put(j, "size", s.size);
  put(j, "mode", s.mode);
  put(j, "filter", s.filter);
  put(j, "scalar_precision", s.scalarPrecision);
  put(j, "sample_distance", s.sampleDistance);
  put(j, "opacity_unit_distance", s.opacityUnitDistance);
  put(j, "slices", s.slices);
  put(j, "resampled", s.resampled);
  if (s.background && s.background->top) {
    j["background"] = {{"bottom", s.background->bottom}, {"top", *s.background->top}};
  } else if (s.background) {
    j["background"] = s.background->bottom;
  }
  put(j, "surfaces", s.surfaces);
  put(j, "outline", s.outline);
  put(j, "shading", s.shading);
  put(j, "scalar_bar", s.scalarBar);
  if (s.quality) {
    json q = json::object();
    put(q, "format", s.quality->format);
    put(q, "jpeg_quality", s.quality->jpegQuality);
    put(q, "subsampling", s.quality->subsampling);
    put(q, "bitrate_kbps", s.quality->bitrateKbps);
    put(q, "crf", s.quality->crf);
    put(q, "still", s.quality->still);
    put(q, "still_quality", s.quality->stillQuality);
    j["quality"] = q;
  }
  put(j, "follow", s.follow);
  return j;
}
json bodyJson(const Play& p) {
  json j{{"fps", p.fps}, {"stride", p.stride}, {"loop", p.loop}};
  put(j, "first", p.first);
  put(j, "last", p.last);
  return j;
}
json bodyJson(const Pause&) {
  return json::object();
}
json bodyJson(const StatsRequest&) {
  return json::object();
}
json bodyJson(const KeyframeRequest&) {
  return json::object();
}
json bodyJson(const HistogramRequest& h) {
  json j{{"bins", h.bins}, {"log", h.log}};
  put(j, "field", h.field);
  put(j, "step", h.step);
  return j;
}

json bodyJson(const PublishGrid& g) {
  json zones = json::array();
  for (const PublishZone& z : g.zones) zones.push_back({{"name", z.name}, {"dims", z.dims}});
  json j{{"dataset", g.dataset}, {"zones", zones}, {"coords", g.coords}};
  put(j, "rank", g.rank);
  put(j, "ranks", g.ranks);
  return j;
}
json bodyJson(const PublishStep& s) {
  json j{{"dataset", s.dataset}, {"time", s.time}, {"field", s.field}};
  put(j, "rank", s.rank);
  return j;
}

}  // namespace

std::uint64_t publishPayloadBytes(const PublishGrid& grid) {
  std::uint64_t nodes = 0;
  for (const PublishZone& z : grid.zones)
    nodes += static_cast<std::uint64_t>(z.dims[0]) * static_cast<std::uint64_t>(z.dims[1]) *
             static_cast<std::uint64_t>(z.dims[2]);
  return nodes * 3 * (grid.coords == "float32" ? 4 : 8);
}

std::uint64_t publishPayloadBytes(const PublishStep&, const std::vector<PublishZone>& zones) {
  std::uint64_t nodes = 0;
  for (const PublishZone& z : zones)
    nodes += static_cast<std::uint64_t>(z.dims[0]) * static_cast<std::uint64_t>(z.dims[1]) *
             static_cast<std::uint64_t>(z.dims[2]);
  return nodes * 4;
}

json toJson(const Request& request) {
  json j = std::visit([](const auto& b) { return bodyJson(b); }, request.body);
  j["type"] = typeName(request.body);
  if (request.id) j["id"] = *request.id;
  return j;
}

}  // namespace warpvis::protocol
