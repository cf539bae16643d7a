#pragma once
// warpvis's wire protocol, version 1: the one definition shared by the daemon, the C++ client
// library and (through a conformance test) the browser client. PROTOCOL.md documents every
// message with an example; each example there is parsed by this code in the tests.
//
// Transport: one WebSocket per session at /ws. Text messages are JSON objects with a "type" and,
// for requests, an optional integer "id" that the answer (or error) carries back. Binary
// messages go from the daemon to the client only: a 64-byte little-endian FrameHeader followed
// by the encoded image (JPEG or PNG).
//
// Parsing is strict: a request with an unknown key, a wrong type or a value out of range is
// refused with an error that names the key ("open.warp_voxels: expected an integer"), never
// silently ignored — a typo in a script must not render the wrong picture.

#include <warpvis/core/ImageEncoding.h>
#include <warpvis/core/Result.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace warpvis::protocol {

inline constexpr int kVersion = 2;  // 2: the frame header grew to 72 bytes (scalar error)

// Error codes on the wire ("code" of an `error` message).
enum class ErrorCode {
  BadMessage,       // not JSON, not an object, no "type", a field of the wrong type
  UnknownType,      // "type" names no request of this version
  InvalidArgument,  // a value out of range or inconsistent
  NotFound,         // a dataset, field or step that does not exist
  LimitExceeded,    // a message, image, warp or session limit
  NotOpen,          // a request that needs an open dataset before `open`
  Unauthorized,     // token missing or wrong (HTTP 401 before the upgrade)
  VersionMismatch,  // the client speaks another protocol version
  Unavailable,      // the renderer or a file cannot be used now
  Internal,         // a bug; the message says what failed
};
const char* toString(ErrorCode code);  // "bad_message", "unknown_type", …
std::optional<ErrorCode> parseErrorCode(std::string_view text);
ErrorCode fromCoreError(warpvis::ErrorCode code);
const std::vector<ErrorCode>& allErrorCodes();

// A protocol error: what the daemon sends as an `error` message.
struct ProtocolError {
  ErrorCode code = ErrorCode::Internal;
  std::string message;
};
ProtocolError fromCore(const warpvis::Error& error);

// ---------------------------------------------------------------------------------------------
// Client → daemon requests.

struct Hello {
  int version = kVersion;
  std::string client;  // free text, logged ("warpvis-web 0.1", "warpvis-client")
};

struct ListDatasets {};

struct Open {
  std::string dataset;
  std::optional<std::string> field;        // default: the dataset's first field
  std::optional<std::int64_t> warpVoxels;  // warp budget; default: the daemon's
  std::optional<std::string> warpMethod;   // "trilinear" (default) or "tetra"
};

// How the frame is encoded: one image each (jpeg, png) or a video stream (h264, vp9) whose last
// frame is followed by a still once frames stop.
struct Quality {
  std::optional<std::string> format;                // "jpeg" (default), "png" (lossless), "h264", "vp9"
  std::optional<int> jpegQuality;                   // 1..100, default 80
  std::optional<std::string> subsampling;           // "420" (default), "422", "444", "gray"
  std::optional<int> bitrateKbps = std::nullopt;    // video: target bitrate; 0 (default): constant quality crf
  std::optional<int> crf = std::nullopt;            // video: constant quality, h264 0..51, vp9 0..63 (default 26)
  std::optional<std::string> still = std::nullopt;  // video: "jpeg" (default), "png" or "none"
  std::optional<int> stillQuality = std::nullopt;   // video: the JPEG still's quality, 1..100 (default 90)
};

// A scene's background: one colour (`top` absent) or a gradient from `bottom` (the bottom row)
// to `top` (the top row).
struct Background {
  std::array<double, 3> bottom{};
  std::optional<std::array<double, 3>> top;
  bool operator==(const Background&) const = default;
};

// A scene delta: every key present replaces that part of the session's scene; absent keys keep
// their values. `camera` may itself be partial (ParaView names, see SceneJson.h); `view`
// [azimuth, elevation] refits the camera to the visible zones from that direction; `fit` refits
// it from the current direction. `zones` lists the visible zones (dataset zone indices; [] is
// all of them).
struct SceneUpdate {
  std::optional<std::string> field;
  std::optional<std::vector<std::int64_t>> zones;
  std::optional<std::int64_t> step;
  std::optional<nlohmann::json> camera;
  std::optional<std::array<double, 2>> view;
  bool fit = false;
  std::optional<nlohmann::json> transfer;  // SceneJson's transfer-function object
  std::optional<std::array<std::int64_t, 2>> size;
  std::optional<std::string> mode;    // raycast | slice | resampled
  std::optional<std::string> filter;  // auto | hardware | manual
  // The scalar texture's storage: float32 | unorm16 | unorm8 (quantised per step, one range
  // over the visible zones; the frame header carries the quantisation error bound).
  std::optional<std::string> scalarPrecision;
  std::optional<double> sampleDistance;  // world units; 0: automatic
  std::optional<double> opacityUnitDistance;
  std::optional<std::int64_t> slices, resampled;
  // `[r, g, b]`: one colour; `{"bottom": [r, g, b], "top": [r, g, b]}`: a vertical gradient.
  std::optional<Background> background;
  // Opaque surfaces in the text form of server/render Surfaces.h ("k=0", "boundary@2:0.8,0.8,0.8");
  // [] none. `outline`: the visible zones' edges.
  std::optional<std::vector<std::string>> surfaces;
  std::optional<bool> outline;
  std::optional<bool> shading;    // gradient lighting of the volume (raycast and slice modes)
  std::optional<bool> scalarBar;  // a scalar bar burned into the frame
  std::optional<Quality> quality;
  // Follow the newest step of a live dataset: the session re-renders whenever a step arrives
  // (frames carry the step). Any other dataset: the session shows its last step.
  std::optional<bool> follow;
};

struct Play {
  double fps = 10.0;
  std::optional<std::int64_t> first, last;  // default: every step
  std::int64_t stride = 1;
  bool loop = true;
};

struct Pause {};
struct StatsRequest {};
// The session's next video frame is a keyframe (a decoder that was reset starts again there);
// answered by a frame of the current scene.
struct KeyframeRequest {};

struct HistogramRequest {
  std::optional<std::string> field;  // default: the scene's
  std::optional<std::int64_t> step;  // default: the scene's
  std::int64_t bins = 64;
  bool log = false;  // bins in log10 of the positive values
};

// Publishing (in situ): each of these requests is followed by one binary client → daemon
// message, a PublishHeader carrying the request's id and then the raw little-endian payload.
// The daemon answers `published` (or `error`) once it has both.
struct PublishZone {
  std::string name;
  std::array<std::int64_t, 3> dims{};
};

// The grid of live dataset "live/DATASET": per zone, x y z interleaved per node (i fastest), as
// float64 (default) or float32 ("coords"). Again with other coordinates: a moving grid (the same
// zones and dims); the daemon builds the new warp and switches to it when it is ready.
struct PublishGrid {
  std::string dataset;  // without the "live/" prefix
  std::vector<PublishZone> zones;
  std::string coords = "float64";  // "float64" or "float32"
  // A parallel simulation: rank `rank` of `ranks` publishes its own blocks (`zones`); the
  // dataset's grid is every rank's zones in rank order, built once every rank has sent its part.
  std::optional<std::int64_t> rank = std::nullopt, ranks = std::nullopt;  // none: one publisher
};

// One field at one time: float32 values of every zone in order (the grid's node counts). A
// time later than the last step's starts a new step; the last step's time adds a field to it.
struct PublishStep {
  std::string dataset;
  double time = 0.0;
  std::string field;
  // A parallel simulation: this rank's part (its zones' values); the step is assembled when
  // every rank's part of (time, field) has arrived.
  std::optional<std::int64_t> rank = std::nullopt;
};

using RequestBody = std::variant<Hello, ListDatasets, Open, SceneUpdate, Play, Pause, StatsRequest, HistogramRequest,
                                 PublishGrid, PublishStep, KeyframeRequest>;

struct Request {
  std::optional<std::int64_t> id;  // echoed in the answer; any integer ≥ 0 the client chooses
  RequestBody body;
};

// The request type name of a body ("scene" for SceneUpdate, …).
const char* typeName(const RequestBody& body);
const std::vector<std::string>& requestTypes();

// Parses one text message. The error carries the request id when it could be read.
struct ParseFailure {
  std::optional<std::int64_t> id;
  ProtocolError error;
};
std::variant<Request, ParseFailure> parseRequest(std::string_view text, std::size_t maxBytes);

// The deepest nesting of objects and arrays a message may have: every message of this protocol
// needs 4 (a transfer function's points); the limit is checked on the text before it is parsed,
// because walking (copying, destroying) deeper JSON recurses once per level and a message within
// the size limit can nest tens of thousands deep.
inline constexpr int kMaxJsonDepth = 32;
// Whether `text` nests objects and arrays deeper than `maxDepth` (brackets inside strings do not
// count). One pass, no allocation.
bool jsonNestingOver(std::string_view text, int maxDepth);

nlohmann::json toJson(const Request& request);  // the client library's serialiser

// ---------------------------------------------------------------------------------------------
// Daemon → client messages (text). Built by the daemon with these functions so each shape is
// defined once; the C++ client reads them with the matching from-JSON functions.

struct Limits {
  std::int64_t maxMessageBytes = 0, maxWidth = 0, maxHeight = 0, maxPixels = 0, maxWarpVoxels = 0, maxSessions = 0;
  double idleSeconds = 0;
  std::int64_t maxPublishBytes = 0;  // the largest publish payload (0: publishing is off)
};

struct HelloReply {
  int version = kVersion;
  std::string server;                     // "warpvisd 0.1.0"
  std::vector<std::string> capabilities;  // "raycast", "slice", "resampled", "jpeg", "png", "play", "histogram"
  Limits limits;
  std::string renderer;  // GL_RENDERER
};

struct DatasetSummary {
  std::string name, description;
  std::vector<std::string> also;  // the same data under other names (other formats); they open too
  bool openable = true;           // false: a file that can never open, `reason` says why
  std::string reason;
};

struct Progress {
  std::string stage;  // "reading", "warp", "uploading"
  double fraction = 0.0;
  std::string message;
};

struct ZoneSummary {
  std::string name;
  std::array<std::int64_t, 3> dims{};
  std::array<double, 3> lo{}, hi{};
};

struct WarpSummary {
  std::array<std::int64_t, 3> resolution{};
  std::string method;
  bool cached = false;      // loaded from the disk cache (no build)
  double buildSeconds = 0;  // or load time
  double errorMeanPct = 0;  // §4 error, % of the box diagonal (all points)
  double errorMaxPct = 0;
  double errorMaxCells = 0;  // the maximum in the zone's mean cell size (0: not measured)
};

// What the daemon found in a field's values at a step over the visible zones (the daemon's
// render::ValueSummary, docs in render/DefaultScene.h): the display range it chose from the
// robust percentiles and the outliers beyond it, and the default transfer function for them.
struct FieldSummary {
  double min = 0, max = 0;                             // finite extremes
  std::array<double, 2> range{0, 1};                   // the display range
  std::int64_t below = 0, above = 0;                   // finite values outside it
  std::int64_t missing = 0;                            // NaN and infinities
  bool constant = false;                               // one value everywhere
  bool suggestLog = false;                             // positive values spanning ≥ 3 decades
  std::optional<std::array<double, 2>> positiveRange;  // the positive values' robust range
  nlohmann::json transfer;                             // the default transfer function (scene.transfer keys)
};

struct Opened {
  std::string dataset;
  std::vector<std::string> fields;
  std::vector<double> times;  // one per step
  std::vector<ZoneSummary> zones;
  std::vector<WarpSummary> warps;  // one per zone
  nlohmann::json scene;            // the session's full scene (SceneUpdate keys, all present)
  std::vector<std::string> notes;
  // Problems of the picture itself, with the reason and what to do: a warp error over half a
  // cell (a feature can be drawn in the neighbouring cell), degenerate or folded cells.
  std::vector<std::string> warnings;
  std::optional<FieldSummary> summary;  // of the scene's field at its step
};

struct PlayState {
  bool playing = false;
  double fps = 0;
  std::int64_t step = 0;
};

struct Histogram {
  std::string field;
  std::int64_t step = 0;
  double lo = 0, hi = 0;
  bool log = false;
  std::vector<std::int64_t> counts;
  std::int64_t nonFinite = 0;           // NaN and infinities, not binned
  std::optional<FieldSummary> summary;  // of the same values (linear histograms only)
};

// The answer to publish_grid / publish_step.
struct Published {
  std::string dataset;               // "live/NAME"
  std::string what;                  // "grid" or "step"
  std::optional<std::int64_t> step;  // the step's index (publish_step)
  double time = 0.0;
  std::int64_t generation = 0;  // grid generation: 1 for the first grid, +1 per moved grid
  bool unchanged = false;       // a grid equal to the current one (a reconnecting publisher)
  // A rank's part: the ranks whose parts of this grid or step have not arrived yet (then `step`
  // is null: the step is not assembled); empty when this part completed it.
  std::vector<std::int64_t> waitingFor = {};
};

// The daemon is going away (a drain: SIGTERM, a rolling restart): the client should reconnect
// now (through the proxy it came by, which sends it to another daemon) and restore its view
// there. Frames already in flight still arrive before the daemon closes the connection.
struct Reconnect {
  std::string reason;          // "draining"
  std::int64_t afterMs = 0;    // wait this long before reconnecting (spreads a fleet's clients)
  std::int64_t closeInMs = 0;  // the daemon closes the connection after at most this long
};

nlohmann::json helloJson(std::optional<std::int64_t> id, const HelloReply& reply);
nlohmann::json reconnectJson(const Reconnect& reconnect);
nlohmann::json publishedJson(std::optional<std::int64_t> id, const Published& published);
nlohmann::json datasetsJson(std::optional<std::int64_t> id, const std::vector<DatasetSummary>& datasets);
nlohmann::json progressJson(std::optional<std::int64_t> id, const Progress& progress);
nlohmann::json openedJson(std::optional<std::int64_t> id, const Opened& opened);
nlohmann::json playStateJson(std::optional<std::int64_t> id, const PlayState& state);
nlohmann::json histogramJson(std::optional<std::int64_t> id, const Histogram& histogram);
nlohmann::json statsJson(std::optional<std::int64_t> id, const nlohmann::json& stats);
nlohmann::json errorJson(std::optional<std::int64_t> id, const ProtocolError& error);

const std::vector<std::string>& serverMessageTypes();

// Reading the daemon's messages (the C++ client and the tests).
Result<HelloReply> helloFromJson(const nlohmann::json& j);
Result<std::vector<DatasetSummary>> datasetsFromJson(const nlohmann::json& j);
Result<Progress> progressFromJson(const nlohmann::json& j);
Result<Opened> openedFromJson(const nlohmann::json& j);
Result<PlayState> playStateFromJson(const nlohmann::json& j);
Result<Histogram> histogramFromJson(const nlohmann::json& j);
Result<ProtocolError> errorFromJson(const nlohmann::json& j);
Result<Published> publishedFromJson(const nlohmann::json& j);
Result<Reconnect> reconnectFromJson(const nlohmann::json& j);

// ---------------------------------------------------------------------------------------------
// The binary frame: a 72-byte little-endian header, then `payloadBytes` of JPEG, PNG, or one
// packet of the session's H.264 (Annex B) or VP9 stream.
//
//  offset size  field
//       0    4  magic "WVFR"
//       4    2  version (kVersion)
//       6    2  header bytes (64)
//       8    8  request id (int64; -1 when the frame answers no request, e.g. playback)
//      16    4  time step index (uint32)
//      20    2  width, 22 2 height (pixels)
//      24    1  encoding (0 JPEG, 1 PNG, 2 H.264, 3 VP9), 25 1 flags (bit 0: playing, bit 1: a
//               video keyframe, bit 2: a still after video frames), 26 2 reserved (0)
//      28    4  frame sequence number of the session (uint32)
//      32    8  step time (float64)
//      40    4  queue ms, 44 4 render ms, 48 4 readback ms, 52 4 encode ms (float32)
//      56    4  warp error in pixels for this view (float32; the warp's largest measured error
//               projected at the nearest point of the zone's box)
//      60    4  payload bytes (uint32)
//      64    4  scalar error (float32): the quantisation error bound of the frame's scalars in
//               field units, half a quantisation step (0: float32 scalars)
//      68    4  grid_ms: a moving grid's change of generation in this frame (float32)
inline constexpr std::size_t kFrameHeaderBytes = 72;
inline constexpr std::array<char, 4> kFrameMagic{'W', 'V', 'F', 'R'};

struct FrameHeader {
  std::int64_t requestId = -1;
  std::uint32_t step = 0;
  std::uint16_t width = 0, height = 0;
  ImageEncoding encoding = ImageEncoding::Jpeg;
  bool playing = false;
  bool keyframe = false;  // video: decodes without the stream's earlier packets
  bool still = false;     // a JPEG or PNG of the last video frame, sent once frames stopped
  std::uint32_t sequence = 0;
  double time = 0.0;
  float queueMs = 0, renderMs = 0, readbackMs = 0, encodeMs = 0;
  float warpErrorPx = 0;
  std::uint32_t payloadBytes = 0;
  float scalarError = 0;  // field units; 0 for float32 scalars
  // A moving grid: what changing to this frame's grid generation cost (its upload, and its warp
  // build the first time it is shown); 0 when the frame shows the grid of the one before.
  float gridMs = 0;
};

// Header + payload in one buffer, ready to send.
std::vector<std::uint8_t> makeFrameMessage(const FrameHeader& header, std::span<const std::uint8_t> payload);

// Reads and checks a binary message: magic, version, header size, payload size equal to what
// follows. The payload is `message.subspan(kFrameHeaderBytes)`.
Result<FrameHeader> readFrameHeader(std::span<const std::uint8_t> message);

// The binary client → daemon message after publish_grid / publish_step: a 24-byte
// little-endian header, then `payloadBytes` of raw little-endian numbers.
//
//  offset size  field
//       0    4  magic "WVPD"
//       4    2  version (kVersion), 6 2 header bytes (24)
//       8    8  request id (int64): the id of the publish request it belongs to
//      16    8  payload bytes (uint64)
inline constexpr std::size_t kPublishHeaderBytes = 24;
inline constexpr std::array<char, 4> kPublishMagic{'W', 'V', 'P', 'D'};

struct PublishHeader {
  std::int64_t requestId = -1;
  std::uint64_t payloadBytes = 0;
};
std::array<std::uint8_t, kPublishHeaderBytes> makePublishHeader(const PublishHeader& header);
// Checks magic, version, header size and that the payload size equals what follows.
Result<PublishHeader> readPublishHeader(std::span<const std::uint8_t> message);

// The payload size a publish request announces: coordinates of every zone (3 numbers per node,
// 8 or 4 bytes each), or float32 values of every zone.
std::uint64_t publishPayloadBytes(const PublishGrid& grid);
std::uint64_t publishPayloadBytes(const PublishStep& step, const std::vector<PublishZone>& zones);

// The protocol as data (version, request and message types, error codes, frame header layout):
// what the browser client's copy is checked against.
nlohmann::json describe();

}  // namespace warpvis::protocol
