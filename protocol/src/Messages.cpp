// Daemon → client messages, error codes, the binary frame header and the protocol description.

#include <warpvis/protocol/Protocol.h>

#include "JsonReader.h"

#include <bit>
#include <cstring>

namespace warpvis::protocol {

using detail::FieldError;
using detail::ObjectReader;
using nlohmann::json;

namespace {

struct CodeName {
  ErrorCode code;
  const char* name;
};
const CodeName kCodes[] = {
    {ErrorCode::BadMessage, "bad_message"},           {ErrorCode::UnknownType, "unknown_type"},
    {ErrorCode::InvalidArgument, "invalid_argument"}, {ErrorCode::NotFound, "not_found"},
    {ErrorCode::LimitExceeded, "limit_exceeded"},     {ErrorCode::NotOpen, "not_open"},
    {ErrorCode::Unauthorized, "unauthorized"},        {ErrorCode::VersionMismatch, "version_mismatch"},
    {ErrorCode::Unavailable, "unavailable"},          {ErrorCode::Internal, "internal"},
};

const char* const kServerTypes[] = {"hello",     "datasets", "progress", "opened",    "play_state",
                                    "histogram", "stats",    "error",    "published", "reconnect"};

json withId(json j, const char* type, std::optional<std::int64_t> id) {
  j["type"] = type;
  j["id"] = id ? json(*id) : json(nullptr);
  return j;
}

// Runs a reader body; FieldError and json errors become a BadData error naming the message.
template <class F>
auto readMessage(const json& j, const char* type, F&& body) -> Result<decltype(body(std::declval<ObjectReader&>()))> {
  try {
    ObjectReader r(j, type);
    auto t = r.string("type");
    if (!t || *t != type) ObjectReader::fail(std::string(type) + ".type", std::string("expected \"") + type + "\"");
    r.raw("id");
    auto value = body(r);
    r.finish();
    return value;
  } catch (const FieldError& e) {
    return makeError(warpvis::ErrorCode::BadData, e.what());
  } catch (const json::exception& e) {
    return makeError(warpvis::ErrorCode::BadData, std::string(type) + ": " + e.what());
  }
}

std::string requiredString(ObjectReader& r, const char* key) {
  auto v = r.string(key);
  if (!v) ObjectReader::fail(r.path(key), "required");
  return *v;
}
double requiredNumber(ObjectReader& r, const char* key) {
  auto v = r.number(key);
  if (!v) ObjectReader::fail(r.path(key), "required");
  return *v;
}
std::int64_t requiredInteger(ObjectReader& r, const char* key) {
  auto v = r.integer(key);
  if (!v) ObjectReader::fail(r.path(key), "required");
  return *v;
}
template <class T>
std::vector<T> arrayOf(ObjectReader& r, const char* key) {
  const json* v = r.raw(key);
  if (!v) return {};
  if (!v->is_array()) ObjectReader::fail(r.path(key), "expected an array");
  return v->get<std::vector<T>>();
}

}  // namespace

const char* toString(ErrorCode code) {
  for (const CodeName& c : kCodes)
    if (c.code == code) return c.name;
  return "internal";
}

std::optional<ErrorCode> parseErrorCode(std::string_view text) {
  for (const CodeName& c : kCodes)
    if (text == c.name) return c.code;
  return std::nullopt;
}

const std::vector<ErrorCode>& allErrorCodes() {
  static const std::vector<ErrorCode> codes = [] {
    std::vector<ErrorCode> v;
    for (const CodeName& c : kCodes) v.push_back(c.code);
    return v;
  }();
  return codes;
}

ErrorCode fromCoreError(warpvis::ErrorCode code) {
  switch (code) {
    case warpvis::ErrorCode::InvalidArgument: return ErrorCode::InvalidArgument;
    case warpvis::ErrorCode::NotFound: return ErrorCode::NotFound;
    case warpvis::ErrorCode::BadData: return ErrorCode::Unavailable;  // a dataset file is bad: not the client's fault
    case warpvis::ErrorCode::LimitExceeded: return ErrorCode::LimitExceeded;
    case warpvis::ErrorCode::Unavailable: return ErrorCode::Unavailable;
    case warpvis::ErrorCode::Internal: return ErrorCode::Internal;
    case warpvis::ErrorCode::Cancelled: return ErrorCode::Unavailable;  // work stopped (a shutdown, nobody waiting)
  }
  return ErrorCode::Internal;
}

ProtocolError fromCore(const warpvis::Error& error) {
  return {fromCoreError(error.code), error.message};
}

const std::vector<std::string>& serverMessageTypes() {
  static const std::vector<std::string> v(std::begin(kServerTypes), std::end(kServerTypes));
  return v;
}

// ---------------------------------------------------------------------------------------------

json helloJson(std::optional<std::int64_t> id, const HelloReply& h) {
  const Limits& l = h.limits;
  return withId({{"version", h.version},
                 {"server", h.server},
                 {"capabilities", h.capabilities},
                 {"renderer", h.renderer},
                 {"limits",
                  {{"max_message_bytes", l.maxMessageBytes},
                   {"max_width", l.maxWidth},
                   {"max_height", l.maxHeight},
                   {"max_pixels", l.maxPixels},
                   {"max_warp_voxels", l.maxWarpVoxels},
                   {"max_sessions", l.maxSessions},
                   {"idle_seconds", l.idleSeconds},
                   {"max_publish_bytes", l.maxPublishBytes}}}},
                "hello", id);
}

json publishedJson(std::optional<std::int64_t> id, const Published& p) {
  return withId({{"dataset", p.dataset},
                 {"what", p.what},
                 {"step", p.step ? json(*p.step) : json(nullptr)},
                 {"time", p.time},
                 {"generation", p.generation},
                 {"unchanged", p.unchanged},
                 {"waiting_for", p.waitingFor}},
                "published", id);
}

json datasetsJson(std::optional<std::int64_t> id, const std::vector<DatasetSummary>& datasets) {
  json list = json::array();
  for (const DatasetSummary& d : datasets) {
    json item{{"name", d.name}, {"description", d.description}};
    if (!d.also.empty()) item["also"] = d.also;
    if (!d.openable) {
      item["openable"] = false;
      item["reason"] = d.reason;
    }
    list.push_back(std::move(item));
  }
  return withId({{"datasets", list}}, "datasets", id);
}

json progressJson(std::optional<std::int64_t> id, const Progress& p) {
  return withId({{"stage", p.stage}, {"fraction", p.fraction}, {"message", p.message}}, "progress", id);
}

namespace {

json summaryJson(const FieldSummary& f) {
  json j{{"min", f.min},          {"max", f.max},         {"range", f.range},       {"below", f.below},
         {"above", f.above},      {"missing", f.missing}, {"constant", f.constant}, {"suggest_log", f.suggestLog},
         {"transfer", f.transfer}};
  if (f.positiveRange) j["positive_range"] = *f.positiveRange;
  return j;
}

FieldSummary summaryFromJson(const json& j, const std::string& where) {
  ObjectReader r(j, where);
  FieldSummary f;
  f.min = r.number("min").value_or(0.0);
  f.max = r.number("max").value_or(0.0);
  if (auto range = r.numbers<2>("range")) f.range = *range;
  f.below = r.integer("below").value_or(0);
  f.above = r.integer("above").value_or(0);
  f.missing = r.integer("missing").value_or(0);
  f.constant = r.boolean("constant").value_or(false);
  f.suggestLog = r.boolean("suggest_log").value_or(false);
  f.positiveRange = r.numbers<2>("positive_range");
  if (auto t = r.object("transfer")) f.transfer = *t;
  r.finish();
  return f;
}

}  // namespace

json openedJson(std::optional<std::int64_t> id, const Opened& o) {
  json zones = json::array();
  for (const ZoneSummary& z : o.zones)
    zones.push_back({{"name", z.name}, {"dims", z.dims}, {"lo", z.lo}, {"hi", z.hi}});
  json warps = json::array();
  for (const WarpSummary& w : o.warps) {
    warps.push_back({{"resolution", w.resolution},
                     {"method", w.method},
                     {"cached", w.cached},
                     {"build_seconds", w.buildSeconds},
                     {"error_mean_pct", w.errorMeanPct},
                     {"error_max_pct", w.errorMaxPct},
                     {"error_max_cells", w.errorMaxCells}});
  }
  json j{{"dataset", o.dataset}, {"fields", o.fields}, {"times", o.times}, {"zones", zones},
         {"warps", warps},       {"scene", o.scene},   {"notes", o.notes}, {"warnings", o.warnings}};
  if (o.summary) j["summary"] = summaryJson(*o.summary);
  return withId(std::move(j), "opened", id);
}

json playStateJson(std::optional<std::int64_t> id, const PlayState& s) {
  return withId({{"playing", s.playing}, {"fps", s.fps}, {"step", s.step}}, "play_state", id);
}

json reconnectJson(const Reconnect& r) {
  return withId({{"reason", r.reason}, {"after_ms", r.afterMs}, {"close_in_ms", r.closeInMs}}, "reconnect",
                std::nullopt);
}

json histogramJson(std::optional<std::int64_t> id, const Histogram& h) {
  json j{{"field", h.field},   {"step", h.step},           {"lo", h.lo}, {"hi", h.hi}, {"log", h.log},
         {"counts", h.counts}, {"non_finite", h.nonFinite}};
  if (h.summary) j["summary"] = summaryJson(*h.summary);
  return withId(std::move(j), "histogram", id);
}

json statsJson(std::optional<std::int64_t> id, const json& stats) {
  return withId({{"stats", stats}}, "stats", id);
}

json errorJson(std::optional<std::int64_t> id, const ProtocolError& e) {
  return withId({{"code", toString(e.code)}, {"message", e.message}}, "error", id);
}

// ---------------------------------------------------------------------------------------------

Result<HelloReply> helloFromJson(const json& j) {
  return readMessage(j, "hello", [](ObjectReader& r) {
    HelloReply h;
    h.version = static_cast<int>(requiredInteger(r, "version"));
    h.server = requiredString(r, "server");
    h.capabilities = arrayOf<std::string>(r, "capabilities");
    h.renderer = r.string("renderer").value_or("");
    if (auto l = r.object("limits")) {
      ObjectReader lr(*l, "hello.limits");
      h.limits.maxMessageBytes = lr.integer("max_message_bytes").value_or(0);
      h.limits.maxWidth = lr.integer("max_width").value_or(0);
      h.limits.maxHeight = lr.integer("max_height").value_or(0);
      h.limits.maxPixels = lr.integer("max_pixels").value_or(0);
      h.limits.maxWarpVoxels = lr.integer("max_warp_voxels").value_or(0);
      h.limits.maxSessions = lr.integer("max_sessions").value_or(0);
      h.limits.idleSeconds = lr.number("idle_seconds").value_or(0.0);
      h.limits.maxPublishBytes = lr.integer("max_publish_bytes").value_or(0);
      lr.finish();
    }
    return h;
  });
}

Result<std::vector<DatasetSummary>> datasetsFromJson(const json& j) {
  return readMessage(j, "datasets", [](ObjectReader& r) {
    std::vector<DatasetSummary> out;
    const json* list = r.raw("datasets");
    if (!list || !list->is_array()) ObjectReader::fail("datasets.datasets", "expected an array");
    for (const json& d : *list) {
      ObjectReader dr(d, "datasets.datasets[]");
      DatasetSummary s;
      s.name = requiredString(dr, "name");
      s.description = dr.string("description").value_or("");
      if (const json* also = dr.raw("also")) {
        if (!also->is_array()) ObjectReader::fail("datasets.datasets[].also", "expected an array of names");
        for (const json& n : *also) {
          if (!n.is_string()) ObjectReader::fail("datasets.datasets[].also[]", "expected a name");
          s.also.push_back(n.get<std::string>());
        }
      }
      s.openable = dr.boolean("openable").value_or(true);
      s.reason = dr.string("reason").value_or("");
      dr.finish();
      out.push_back(std::move(s));
    }
    return out;
  });
}

Result<Progress> progressFromJson(const json& j) {
  return readMessage(j, "progress", [](ObjectReader& r) {
    Progress p;
    p.stage = requiredString(r, "stage");
    p.fraction = requiredNumber(r, "fraction");
    p.message = r.string("message").value_or("");
    return p;
  });
}

Result<Opened> openedFromJson(const json& j) {
  return readMessage(j, "opened", [](ObjectReader& r) {
    Opened o;
    o.dataset = requiredString(r, "dataset");
    o.fields = arrayOf<std::string>(r, "fields");
    o.times = arrayOf<double>(r, "times");
    o.notes = arrayOf<std::string>(r, "notes");
    o.warnings = arrayOf<std::string>(r, "warnings");
    if (const json* zones = r.raw("zones")) {
      for (const json& z : *zones) {
        ObjectReader zr(z, "opened.zones[]");
        ZoneSummary s;
        s.name = zr.string("name").value_or("");
        s.dims = *zr.integers<3>("dims", 0, std::int64_t{1} << 40);
        s.lo = *zr.numbers<3>("lo");
        s.hi = *zr.numbers<3>("hi");
        zr.finish();
        o.zones.push_back(std::move(s));
      }
    }
    if (const json* warps = r.raw("warps")) {
      for (const json& w : *warps) {
        ObjectReader wr(w, "opened.warps[]");
        WarpSummary s;
        s.resolution = *wr.integers<3>("resolution", 0, std::int64_t{1} << 40);
        s.method = wr.string("method").value_or("");
        s.cached = wr.boolean("cached").value_or(false);
        s.buildSeconds = wr.number("build_seconds").value_or(0.0);
        s.errorMeanPct = wr.number("error_mean_pct").value_or(0.0);
        s.errorMaxPct = wr.number("error_max_pct").value_or(0.0);
        s.errorMaxCells = wr.number("error_max_cells").value_or(0.0);
        wr.finish();
        o.warps.push_back(s);
      }
    }
    if (auto s = r.object("scene")) o.scene = *s;
    if (auto s = r.object("summary")) o.summary = summaryFromJson(*s, "opened.summary");
    return o;
  });
}

Result<PlayState> playStateFromJson(const json& j) {
  return readMessage(j, "play_state", [](ObjectReader& r) {
    PlayState s;
    s.playing = r.boolean("playing").value_or(false);
    s.fps = r.number("fps").value_or(0.0);
    s.step = r.integer("step").value_or(0);
    return s;
  });
}

Result<Histogram> histogramFromJson(const json& j) {
  return readMessage(j, "histogram", [](ObjectReader& r) {
    Histogram h;
    h.field = requiredString(r, "field");
    h.step = requiredInteger(r, "step");
    h.lo = requiredNumber(r, "lo");
    h.hi = requiredNumber(r, "hi");
    h.log = r.boolean("log").value_or(false);
    h.counts = arrayOf<std::int64_t>(r, "counts");
    h.nonFinite = r.integer("non_finite").value_or(0);
    if (auto s = r.object("summary")) h.summary = summaryFromJson(*s, "histogram.summary");
    return h;
  });
}

Result<ProtocolError> errorFromJson(const json& j) {
  return readMessage(j, "error", [](ObjectReader& r) {
    const std::string code = requiredString(r, "code");
    auto c = parseErrorCode(code);
    if (!c) ObjectReader::fail("error.code", "unknown code '" + code + "'");
    return ProtocolError{*c, requiredString(r, "message")};
  });
}

Result<Published> publishedFromJson(const json& j) {
  return readMessage(j, "published", [](ObjectReader& r) {
    Published p;
    p.dataset = requiredString(r, "dataset");
    p.what = requiredString(r, "what");
    if (p.what != "grid" && p.what != "step") ObjectReader::fail("published.what", "expected \"grid\" or \"step\"");
    p.step = r.integer("step", 0);
    p.time = r.number("time").value_or(0.0);
    p.generation = r.integer("generation", 0).value_or(0);
    p.unchanged = r.boolean("unchanged").value_or(false);
    if (const json* w = r.raw("waiting_for")) {
      if (!w->is_array()) ObjectReader::fail("published.waiting_for", "expected an array of ranks");
      for (const json& v : *w) {
        if (!v.is_number_integer()) ObjectReader::fail("published.waiting_for", "expected integer ranks");
        p.waitingFor.push_back(v.get<std::int64_t>());
      }
    }
    return p;
  });
}

Result<Reconnect> reconnectFromJson(const json& j) {
  return readMessage(j, "reconnect", [](ObjectReader& r) {
    Reconnect m;
    m.reason = requiredString(r, "reason");
    m.afterMs = r.integer("after_ms", 0).value_or(0);
    m.closeInMs = r.integer("close_in_ms", 0).value_or(0);
    return m;
  });
}

// ---------------------------------------------------------------------------------------------
// Frame header. Written byte by byte in little-endian order so the layout does not depend on
// the host or on struct padding.

namespace {

template <class T>
void putLE(std::uint8_t* at, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  std::memcpy(at, bytes, sizeof(T));
}

template <class T>
T getLE(const std::uint8_t* at) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, at, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

struct HeaderField {
  const char* name;
  int offset, size;
  const char* type;
};
const HeaderField kHeaderFields[] = {
    {"magic", 0, 4, "ascii"},           {"version", 4, 2, "uint16"},         {"header_bytes", 6, 2, "uint16"},
    {"request_id", 8, 8, "int64"},      {"step", 16, 4, "uint32"},           {"width", 20, 2, "uint16"},
    {"height", 22, 2, "uint16"},        {"encoding", 24, 1, "uint8"},        {"flags", 25, 1, "uint8"},
    {"reserved", 26, 2, "uint16"},      {"sequence", 28, 4, "uint32"},       {"time", 32, 8, "float64"},
    {"queue_ms", 40, 4, "float32"},     {"render_ms", 44, 4, "float32"},     {"readback_ms", 48, 4, "float32"},
    {"encode_ms", 52, 4, "float32"},    {"warp_error_px", 56, 4, "float32"}, {"payload_bytes", 60, 4, "uint32"},
    {"scalar_error", 64, 4, "float32"}, {"grid_ms", 68, 4, "float32"},
};

}  // namespace

std::vector<std::uint8_t> makeFrameMessage(const FrameHeader& h, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out(kFrameHeaderBytes + payload.size(), 0);
  std::uint8_t* p = out.data();
  std::memcpy(p, kFrameMagic.data(), 4);
  putLE<std::uint16_t>(p + 4, static_cast<std::uint16_t>(kVersion));
  putLE<std::uint16_t>(p + 6, static_cast<std::uint16_t>(kFrameHeaderBytes));
  putLE<std::int64_t>(p + 8, h.requestId);
  putLE<std::uint32_t>(p + 16, h.step);
  putLE<std::uint16_t>(p + 20, h.width);
  putLE<std::uint16_t>(p + 22, h.height);
  p[24] = static_cast<std::uint8_t>(h.encoding);
  p[25] = static_cast<std::uint8_t>((h.playing ? 1 : 0) | (h.keyframe ? 2 : 0) | (h.still ? 4 : 0));
  putLE<std::uint32_t>(p + 28, h.sequence);
  putLE<double>(p + 32, h.time);
  putLE<float>(p + 40, h.queueMs);
  putLE<float>(p + 44, h.renderMs);
  putLE<float>(p + 48, h.readbackMs);
  putLE<float>(p + 52, h.encodeMs);
  putLE<float>(p + 56, h.warpErrorPx);
  putLE<std::uint32_t>(p + 60, static_cast<std::uint32_t>(payload.size()));
  putLE<float>(p + 64, h.scalarError);
  putLE<float>(p + 68, h.gridMs);
  if (!payload.empty()) std::memcpy(p + kFrameHeaderBytes, payload.data(), payload.size());
  return out;
}

Result<FrameHeader> readFrameHeader(std::span<const std::uint8_t> m) {
  using warpvis::ErrorCode;
  if (m.size() < kFrameHeaderBytes) {
    return makeError(ErrorCode::BadData, "frame: " + std::to_string(m.size()) + " bytes is shorter than the " +
                                             std::to_string(kFrameHeaderBytes) + "-byte header");
  }
  const std::uint8_t* p = m.data();
  if (std::memcmp(p, kFrameMagic.data(), 4) != 0) return makeError(ErrorCode::BadData, "frame: magic is not WVFR");
  if (const auto v = getLE<std::uint16_t>(p + 4); v != kVersion) {
    return makeError(ErrorCode::BadData,
                     "frame: version " + std::to_string(v) + ", expected " + std::to_string(kVersion));
  }
  if (getLE<std::uint16_t>(p + 6) != kFrameHeaderBytes)
    return makeError(ErrorCode::BadData, "frame: header size is not " + std::to_string(kFrameHeaderBytes));
  if (p[24] > static_cast<std::uint8_t>(ImageEncoding::Vp9))
    return makeError(ErrorCode::BadData, "frame: unknown encoding " + std::to_string(p[24]));
  FrameHeader h;
  h.requestId = getLE<std::int64_t>(p + 8);
  h.step = getLE<std::uint32_t>(p + 16);
  h.width = getLE<std::uint16_t>(p + 20);
  h.height = getLE<std::uint16_t>(p + 22);
  h.encoding = static_cast<ImageEncoding>(p[24]);
  h.playing = (p[25] & 1) != 0;
  h.keyframe = (p[25] & 2) != 0;
  h.still = (p[25] & 4) != 0;
  h.sequence = getLE<std::uint32_t>(p + 28);
  h.time = getLE<double>(p + 32);
  h.queueMs = getLE<float>(p + 40);
  h.renderMs = getLE<float>(p + 44);
  h.readbackMs = getLE<float>(p + 48);
  h.encodeMs = getLE<float>(p + 52);
  h.warpErrorPx = getLE<float>(p + 56);
  h.payloadBytes = getLE<std::uint32_t>(p + 60);
  h.scalarError = getLE<float>(p + 64);
  h.gridMs = getLE<float>(p + 68);
  if (h.payloadBytes != m.size() - kFrameHeaderBytes) {
    return makeError(ErrorCode::BadData, "frame: header says " + std::to_string(h.payloadBytes) +
                                             " payload bytes, message has " +
                                             std::to_string(m.size() - kFrameHeaderBytes));
  }
  return h;
}

std::array<std::uint8_t, kPublishHeaderBytes> makePublishHeader(const PublishHeader& h) {
  std::array<std::uint8_t, kPublishHeaderBytes> out{};
  std::memcpy(out.data(), kPublishMagic.data(), 4);
  putLE<std::uint16_t>(out.data() + 4, static_cast<std::uint16_t>(kVersion));
  putLE<std::uint16_t>(out.data() + 6, static_cast<std::uint16_t>(kPublishHeaderBytes));
  putLE<std::int64_t>(out.data() + 8, h.requestId);
  putLE<std::uint64_t>(out.data() + 16, h.payloadBytes);
  return out;
}

Result<PublishHeader> readPublishHeader(std::span<const std::uint8_t> m) {
  using warpvis::ErrorCode;
  if (m.size() < kPublishHeaderBytes) {
    return makeError(ErrorCode::InvalidArgument,
                     "publish data: " + std::to_string(m.size()) + " bytes is shorter than the 24-byte header");
  }
  const std::uint8_t* p = m.data();
  if (std::memcmp(p, kPublishMagic.data(), 4) != 0) {
    return makeError(ErrorCode::InvalidArgument, "publish data: magic is not WVPD");
  }
  if (const auto v = getLE<std::uint16_t>(p + 4); v != kVersion) {
    return makeError(ErrorCode::InvalidArgument,
                     "publish data: version " + std::to_string(v) + ", expected " + std::to_string(kVersion));
  }
  if (getLE<std::uint16_t>(p + 6) != kPublishHeaderBytes) {
    return makeError(ErrorCode::InvalidArgument, "publish data: header size is not 24");
  }
  PublishHeader h;
  h.requestId = getLE<std::int64_t>(p + 8);
  h.payloadBytes = getLE<std::uint64_t>(p + 16);
  if (h.payloadBytes != m.size() - kPublishHeaderBytes) {
    return makeError(ErrorCode::InvalidArgument, "publish data: header says " + std::to_string(h.payloadBytes) +
                                                     " payload bytes, message has " +
                                                     std::to_string(m.size() - kPublishHeaderBytes));
  }
  return h;
}

json describe() {
  json fields = json::array();
  for (const HeaderField& f : kHeaderFields) {
    fields.push_back({{"name", f.name}, {"offset", f.offset}, {"size", f.size}, {"type", f.type}});
  }
  json codes = json::array();
  for (const CodeName& c : kCodes) codes.push_back(c.name);
  return {{"version", kVersion},
          {"requests", requestTypes()},
          {"messages", serverMessageTypes()},
          {"error_codes", codes},
          {"frame",
           {{"magic", std::string(kFrameMagic.begin(), kFrameMagic.end())},
            {"header_bytes", kFrameHeaderBytes},
            {"encodings", {"jpeg", "png", "h264", "vp9"}},
            {"flags", {{"playing", 1}, {"keyframe", 2}, {"still", 4}}},
            {"fields", fields}}},
          {"publish",
           {{"magic", std::string(kPublishMagic.begin(), kPublishMagic.end())},
            {"header_bytes", kPublishHeaderBytes},
            {"fields",
             {{{"name", "magic"}, {"offset", 0}, {"size", 4}, {"type", "ascii"}},
              {{"name", "version"}, {"offset", 4}, {"size", 2}, {"type", "uint16"}},
              {{"name", "header_bytes"}, {"offset", 6}, {"size", 2}, {"type", "uint16"}},
              {{"name", "request_id"}, {"offset", 8}, {"size", 8}, {"type", "int64"}},
              {{"name", "payload_bytes"}, {"offset", 16}, {"size", 8}, {"type", "uint64"}}}}}}};
}

}  // namespace warpvis::protocol
