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
  r.finish();
  return q;
}

SceneUpdate readBody(ObjectReader& r, TypeTag<SceneUpdate>) {
  SceneUpdate s;
  s.field = r.string("field");
  s.zone = r.integer("zone", 0, std::int64_t{1} << 31);
  s.step = r.integer("step", 0, std::int64_t{1} << 31);
  s.camera = r.object("camera");
  s.view = r.numbers<2>("view");
  if (auto v = r.boolean("fit")) s.fit = *v;
  s.transfer = r.object("transfer");
  s.size = r.integers<2>("size", 1, 1 << 20);
  s.mode = r.string("mode");
  s.filter = r.string("filter");
  s.sampleDistance = r.number("sample_distance");
  s.opacityUnitDistance = r.number("opacity_unit_distance");
  s.slices = r.integer("slices", 1, 1 << 20);
  s.resampled = r.integer("resampled", 2, 1 << 14);
  s.background = r.numbers<3>("background");
  if (auto q = r.object("quality")) s.quality = readQuality(*q);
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
    {"hello", readAs<Hello>},        {"list_datasets", readAs<ListDatasets>},
    {"open", readAs<Open>},          {"scene", readAs<SceneUpdate>},
    {"play", readAs<Play>},          {"pause", readAs<Pause>},
    {"stats", readAs<StatsRequest>}, {"histogram", readAs<HistogramRequest>},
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

std::variant<Request, ParseFailure> parseRequest(std::string_view text, std::size_t maxBytes) {
  if (text.size() > maxBytes) {
    return ParseFailure{std::nullopt,
                        {ErrorCode::LimitExceeded, "message of " + std::to_string(text.size()) +
                                                       " bytes is over the limit of " + std::to_string(maxBytes)}};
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
  put(j, "zone", s.zone);
  put(j, "step", s.step);
  put(j, "camera", s.camera);
  put(j, "view", s.view);
  if (s.fit) j["fit"] = true;
  put(j, "transfer", s.transfer);
  put(j, "size", s.size);
  put(j, "mode", s.mode);
  put(j, "filter", s.filter);
  put(j, "sample_distance", s.sampleDistance);
  put(j, "opacity_unit_distance", s.opacityUnitDistance);
  put(j, "slices", s.slices);
  put(j, "resampled", s.resampled);
  put(j, "background", s.background);
  if (s.quality) {
    json q = json::object();
    put(q, "format", s.quality->format);
    put(q, "jpeg_quality", s.quality->jpegQuality);
    put(q, "subsampling", s.quality->subsampling);
    j["quality"] = q;
  }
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
json bodyJson(const HistogramRequest& h) {
  json j{{"bins", h.bins}, {"log", h.log}};
  put(j, "field", h.field);
  put(j, "step", h.step);
  return j;
}

}  // namespace

json toJson(const Request& request) {
  json j = std::visit([](const auto& b) { return bodyJson(b); }, request.body);
  j["type"] = typeName(request.body);
  if (request.id) j["id"] = *request.id;
  return j;
}

}  // namespace warpvis::protocol
