#include <warpvis/protocol/Protocol.h>

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace warpvis::protocol {
namespace {

using nlohmann::json;

Request parseOk(const std::string& text) {
  auto r = parseRequest(text, 1 << 16);
  if (auto* f = std::get_if<ParseFailure>(&r)) {
    ADD_FAILURE() << text << ": " << f->error.message;
    return {};
  }
  return std::get<Request>(r);
}

ParseFailure parseBad(const std::string& text, std::size_t limit = 1 << 16) {
  auto r = parseRequest(text, limit);
  if (auto* f = std::get_if<ParseFailure>(&r)) return *f;
  ADD_FAILURE() << text << " was accepted";
  return {};
}

TEST(ProtocolTest, EveryRequestRoundTripsThroughItsJson) {
  SceneUpdate s;
  s.field = "density";
  s.step = 3;
  s.camera = json{{"position", {1, 2, 3}}};
  s.view = std::array<double, 2>{30, 20};
  s.fit = true;
  s.size = std::array<std::int64_t, 2>{640, 480};
  s.mode = "slice";
  s.slices = 200;
  s.background = Background{{0.1, 0.2, 0.3}, std::nullopt};
  s.surfaces = std::vector<std::string>{"k=0", "boundary@1:0.5,0.5,0.5"};
  s.outline = true;
  s.shading = true;
  s.scalarBar = true;
  s.quality = Quality{"jpeg", 90, "444"};
  Play p;
  p.fps = 24;
  p.first = 2;
  p.loop = false;
  SceneUpdate gradient;
  gradient.background = Background{{0.0, 0.0, 0.1}, std::array<double, 3>{0.4, 0.5, 0.6}};
  SceneUpdate video;
  video.quality = Quality{"vp9", std::nullopt, std::nullopt, 2500, 31, "png", 85};
  const std::vector<RequestBody> bodies = {Hello{1, "t"},
                                           ListDatasets{},
                                           Open{"a/b", "f", 4096, "tetra"},
                                           s,
                                           gradient,
                                           video,
                                           p,
                                           Pause{},
                                           StatsRequest{},
                                           HistogramRequest{"f", 1, 32, true},
                                           KeyframeRequest{}};
  for (const RequestBody& body : bodies) {
    Request r{7, body};
    const std::string text = toJson(r).dump();
    Request back = parseOk(text);
    EXPECT_EQ(back.id, 7);
    EXPECT_EQ(back.body.index(), body.index()) << text;
    EXPECT_EQ(toJson(back), toJson(r)) << text;
  }
}

TEST(ProtocolTest, MalformedRequestsAreRefusedNamingWhatIsWrong) {
  EXPECT_EQ(parseBad("nope").error.code, ErrorCode::BadMessage);
  EXPECT_EQ(parseBad("3").error.message, "message is not a JSON object");
  EXPECT_EQ(parseBad(R"({"id":1})").id, 1);
  EXPECT_EQ(parseBad(R"({"type":"zoom","id":2})").error.code, ErrorCode::UnknownType);
  auto f = parseBad(R"({"type":"open","id":3,"dataset":"x","colour":1})");
  EXPECT_EQ(f.id, 3);
  EXPECT_EQ(f.error.message, "open.colour: unknown key");
  EXPECT_EQ(parseBad(R"({"type":"open","dataset":""})").error.message, "open.dataset: required: the dataset's name");
  EXPECT_EQ(parseBad(R"({"type":"scene","size":[640]})").error.message, "scene.size: expected 2 integers");
  EXPECT_EQ(parseBad(R"({"type":"scene","step":1.5})").error.message, "scene.step: expected an integer");
  EXPECT_EQ(parseBad(R"({"type":"scene","step":-1})").error.message, "scene.step: -1 is outside 0..2147483648");
  EXPECT_EQ(parseBad(R"({"type":"scene","quality":{"jpeg_quality":101}})").error.message,
            "scene.quality.jpeg_quality: 101 is outside 1..100");
  EXPECT_EQ(parseBad(R"({"type":"scene","quality":{"bitrate_kbps":-5}})").error.message,
            "scene.quality.bitrate_kbps: -5 is outside 0..200000");
  EXPECT_EQ(parseBad(R"({"type":"scene","quality":{"crf":64}})").error.message,
            "scene.quality.crf: 64 is outside 0..63");
  EXPECT_EQ(parseBad(R"({"type":"keyframe","now":true})").error.message, "keyframe.now: unknown key");
  EXPECT_EQ(parseBad(R"({"type":"scene","surfaces":[3]})").error.message,
            "scene.surfaces[0]: expected a surface text of at most 128 characters (boundary, i=N, j=N, k=N)");
  EXPECT_EQ(parseBad(R"({"type":"scene","outline":1})").error.message, "scene.outline: expected true or false");
  EXPECT_EQ(parseBad(R"({"type":"scene","background":{"bottom":[0,0,0]}})").error.message,
            "scene.background: a gradient needs \"bottom\" and \"top\", each [r, g, b]");
  EXPECT_EQ(parseBad(R"({"type":"scene","background":{"bottom":[0,0,0],"top":[1,1],"x":1}})").error.message,
            "scene.background.top: expected 3 numbers");
  EXPECT_EQ(parseBad(R"({"type":"scene","background":{"bottom":[0,0,0],"top":[1,1,1],"x":1}})").error.message,
            "scene.background.x: unknown key");
  EXPECT_EQ(parseBad(R"({"type":"play","fps":0})").error.message, "play.fps: 0.000000 is outside (0, 240]");
  EXPECT_EQ(parseBad(R"({"type":"hello","id":-4})").error.message, "message.id: -4 is outside 0..9007199254740991");
  EXPECT_EQ(parseBad(std::string(100, ' '), 50).error.code, ErrorCode::LimitExceeded);
  // Integral floats are integers (JavaScript has no other kind).
  EXPECT_EQ(std::get<SceneUpdate>(parseOk(R"({"type":"scene","step":2.0})").body).step, 2);
}

// JSON nested past any message's need is refused before anything walks it: 60 000 levels in one
// camera (a 420 KB message, within a 1 MiB limit) overflowed the stack of the thread that read it
// (issue 18). Brackets inside strings are text, not nesting.
TEST(ProtocolTest, DeeplyNestedJsonIsRefusedBeforeItIsWalked) {
  std::string deep = R"({"type":"scene","id":7,"camera":{"position":)";
  for (int i = 0; i < 60000; ++i) deep += R"({"":)";
  deep += "1";
  deep += std::string(60000, '}');
  deep += "}}";
  const ParseFailure f = parseBad(deep, std::size_t{1} << 20);
  EXPECT_EQ(f.error.code, ErrorCode::BadMessage);
  EXPECT_EQ(f.error.message, "message nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  std::string arrays =
      R"({"type":"scene","id":8,"transfer":)" + std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']') + "}";
  EXPECT_EQ(parseBad(arrays).error.message, "message nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  // At the limit: parsed (and refused for what it says, not for its depth).
  std::string atLimit = R"({"type":"scene","transfer":)" + std::string(kMaxJsonDepth - 1, '[') +
                        std::string(kMaxJsonDepth - 1, ']') + "}";
  EXPECT_EQ(parseBad(atLimit).error.message.find("nests deeper"), std::string::npos);
  EXPECT_EQ(jsonNestingOver(R"({"a":"[[[[[[[[\"{{{{"})", 2), false) << "brackets in strings are text";
  EXPECT_EQ(jsonNestingOver(R"([[[1]]])", 2), true);
  EXPECT_EQ(jsonNestingOver(R"([[1]])", 2), false);
}

TEST(ProtocolTest, FrameHeaderRoundTripsAndRefusesDamage) {
  FrameHeader h;
  h.requestId = 1234567890123;
  h.step = 77;
  h.width = 640;
  h.height = 480;
  h.encoding = ImageEncoding::Png;
  h.playing = true;
  h.sequence = 9;
  h.time = 1.25;
  h.queueMs = 1.5f;
  h.renderMs = 20.25f;
  h.readbackMs = 0.75f;
  h.encodeMs = 3.0f;
  h.warpErrorPx = 0.125f;
  const std::vector<std::uint8_t> payload = {1, 2, 3, 4, 5};
  auto m = makeFrameMessage(h, payload);
  ASSERT_EQ(m.size(), kFrameHeaderBytes + 5);
  EXPECT_EQ(std::string(m.begin(), m.begin() + 4), "WVFR");
  EXPECT_EQ(m[20] | (m[21] << 8), 640);  // little-endian at the documented offset
  auto back = readFrameHeader(m);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->requestId, h.requestId);
  EXPECT_EQ(back->step, 77u);
  EXPECT_EQ(back->height, 480);
  EXPECT_EQ(back->encoding, ImageEncoding::Png);
  EXPECT_TRUE(back->playing);
  EXPECT_EQ(back->sequence, 9u);
  EXPECT_EQ(back->time, 1.25);
  EXPECT_EQ(back->renderMs, 20.25f);
  EXPECT_EQ(back->warpErrorPx, 0.125f);
  EXPECT_EQ(back->payloadBytes, 5u);

  auto truncated = m;
  truncated.pop_back();
  EXPECT_FALSE(readFrameHeader(truncated));
  auto badMagic = m;
  badMagic[0] = 'X';
  EXPECT_FALSE(readFrameHeader(badMagic));
  EXPECT_FALSE(readFrameHeader(std::span(m).first(10)));
}

// A video frame: encodings 2 and 3 and the keyframe and still flags, each at its documented bit.
TEST(ProtocolTest, VideoFrameHeadersCarryCodecKeyframeAndStill) {
  FrameHeader h;
  h.encoding = ImageEncoding::Vp9;
  h.keyframe = true;
  auto m = makeFrameMessage(h, std::vector<std::uint8_t>{9});
  EXPECT_EQ(m[24], 3);
  EXPECT_EQ(m[25], 2);
  auto back = readFrameHeader(m);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->encoding, ImageEncoding::Vp9);
  EXPECT_TRUE(back->keyframe);
  EXPECT_FALSE(back->still);
  EXPECT_FALSE(back->playing);
  h.encoding = ImageEncoding::Jpeg;
  h.keyframe = false;
  h.still = true;
  h.playing = true;
  m = makeFrameMessage(h, std::vector<std::uint8_t>{9});
  EXPECT_EQ(m[25], 5);
  back = readFrameHeader(m);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->still);
  EXPECT_TRUE(back->playing);
  m[24] = 4;  // no such encoding
  auto bad = readFrameHeader(m);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, "frame: unknown encoding 4");
}

TEST(ProtocolTest, ServerMessagesReadBackThroughTheClientParsers) {
  HelloReply h;
  h.server = "warpvisd x";
  h.capabilities = {"raycast"};
  h.limits.maxWidth = 8192;
  auto hb = helloFromJson(helloJson(1, h));
  ASSERT_TRUE(hb) << hb.error().message;
  EXPECT_EQ(hb->limits.maxWidth, 8192);
  Opened o;
  o.dataset = "d";
  o.fields = {"f"};
  o.times = {0.0, 1.0};
  o.zones = {{"z", {2, 3, 4}, {0, 0, 0}, {1, 1, 1}}};
  o.warps = {{{8, 8, 8}, "trilinear", true, 0.5, 0.01, 0.2}};
  o.scene = json{{"step", 0}};
  FieldSummary fs;
  fs.min = -1;
  fs.max = 9;
  fs.range = {0, 5};
  fs.below = 3;
  fs.above = 4;
  fs.suggestLog = true;
  fs.positiveRange = std::array<double, 2>{0.1, 5};
  fs.transfer = json{{"preset", "viridis"}};
  o.summary = fs;
  auto ob = openedFromJson(openedJson(2, o));
  ASSERT_TRUE(ob) << ob.error().message;
  EXPECT_EQ(ob->zones[0].dims[2], 4);
  EXPECT_TRUE(ob->warps[0].cached);
  ASSERT_TRUE(ob->summary);
  EXPECT_EQ(ob->summary->range[1], 5.0);
  EXPECT_EQ(ob->summary->below, 3);
  EXPECT_EQ(ob->summary->above, 4);
  EXPECT_TRUE(ob->summary->suggestLog);
  EXPECT_FALSE(ob->summary->constant);
  EXPECT_EQ((*ob->summary->positiveRange)[0], 0.1);
  EXPECT_EQ(ob->summary->transfer["preset"], "viridis");
  Histogram hist;
  hist.field = "f";
  hist.counts = {1, 2};
  hist.summary = fs;
  auto hb2 = histogramFromJson(histogramJson(4, hist));
  ASSERT_TRUE(hb2) << hb2.error().message;
  ASSERT_TRUE(hb2->summary);
  EXPECT_EQ(hb2->summary->min, -1.0);
  json bad = histogramJson(4, hist);
  bad["summary"]["extra"] = 1;
  EXPECT_FALSE(histogramFromJson(bad)) << "an unknown summary key";
  auto eb = errorFromJson(errorJson(3, {ErrorCode::NotOpen, "open first"}));
  ASSERT_TRUE(eb);
  EXPECT_EQ(eb->code, ErrorCode::NotOpen);
  EXPECT_FALSE(errorFromJson(json{{"type", "error"}, {"code", "weird"}, {"message", "m"}}));
  EXPECT_FALSE(helloFromJson(json{{"type", "hello"}, {"version", 1}, {"server", "s"}, {"extra", 1}}));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every ```json example in PROTOCOL.md is a message of this version: requests parse, daemon
// messages read back through their parsers, and every request and message type has an example.
TEST(ProtocolConformanceTest, EveryExampleInProtocolMdIsValid) {
  const std::string md = readFile(std::string(WARPVIS_SOURCE_DIR) + "/protocol/PROTOCOL.md");
  ASSERT_FALSE(md.empty());
  const std::regex block("```json\\n([\\s\\S]*?)```");
  std::set<std::string> requests, messages;
  int examples = 0;
  for (std::sregex_iterator it(md.begin(), md.end(), block), end; it != end; ++it) {
    const std::string text = (*it)[1].str();
    json j = json::parse(text, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << text;
    ++examples;
    const std::string type = j.value("type", "");
    const std::string direction = j.contains("id") && j["id"].is_null() ? "daemon" : "";
    auto r = parseRequest(text, 1 << 20);
    const bool isRequest = std::holds_alternative<Request>(r);
    bool isMessage = false;
    if (type == "hello" && j.contains("server")) isMessage = bool(helloFromJson(j));
    if (type == "datasets") isMessage = bool(datasetsFromJson(j));
    if (type == "progress") isMessage = bool(progressFromJson(j));
    if (type == "opened") isMessage = bool(openedFromJson(j));
    if (type == "play_state") isMessage = bool(playStateFromJson(j));
    if (type == "histogram" && j.contains("counts")) isMessage = bool(histogramFromJson(j));
    if (type == "stats" && j.contains("stats")) isMessage = true;
    if (type == "error") isMessage = bool(errorFromJson(j));
    if (type == "published") isMessage = bool(publishedFromJson(j));
    if (type == "reconnect") isMessage = bool(reconnectFromJson(j));
    EXPECT_TRUE(isRequest || isMessage) << "PROTOCOL.md example is neither a valid request nor message:\n" << text;
    (isMessage ? messages : requests).insert(type);
    static_cast<void>(direction);
  }
  EXPECT_GE(examples, 16);
  for (const std::string& t : requestTypes()) EXPECT_TRUE(requests.count(t)) << "no request example of " << t;
  for (const std::string& t : serverMessageTypes()) EXPECT_TRUE(messages.count(t)) << "no message example of " << t;
}

// The browser client's protocol constants (client/web/protocol.js) equal describe().
TEST(ProtocolConformanceTest, TheBrowserClientsCopyMatchesTheDefinition) {
  const std::string js = readFile(std::string(WARPVIS_SOURCE_DIR) + "/client/web/protocol.js");
  const auto begin = js.find("/* BEGIN PROTOCOL */");
  const auto end = js.find("/* END PROTOCOL */");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const std::string body = js.substr(begin + 20, end - begin - 20);
  json copy = json::parse(body, nullptr, false);
  ASSERT_FALSE(copy.is_discarded()) << "the block between the markers must be plain JSON:\n" << body;
  EXPECT_EQ(copy, describe()) << "client/web/protocol.js is out of date; put this between its markers:\n"
                              << describe().dump(2);
}

}  // namespace
}  // namespace warpvis::protocol
