#include <warpvis/render/SceneJson.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace warpvis::render {
namespace {

using nlohmann::json;

template <class T>
void expectError(const Result<T>& r, const std::string& prefix, ErrorCode code = ErrorCode::InvalidArgument) {
  ASSERT_FALSE(r) << "accepted; expected " << prefix;
  EXPECT_EQ(r.error().message.rfind(prefix, 0), 0u) << "'" << r.error().message << "' should start with " << prefix;
  EXPECT_EQ(r.error().code, code) << r.error().message;
}

json parsed(const std::string& text) {
  auto j = parseJsonText(text, "test");
  EXPECT_TRUE(j) << j.error().message;
  return j ? *j : json();
}

TEST(SceneJsonTest, CameraRoundTripsExactly) {
  Camera c;
  c.position = {0.1, -1.0 / 3.0, 1e-17};
  c.focalPoint = {2.5, std::sqrt(2.0), -7.0};
  c.viewUp = {0.0, 0.6, 0.8};
  c.viewAngle = 33.3;
  c.parallelScale = 1.0 / 7.0;
  c.projection = Projection::Orthographic;
  const json j = toJson(c);
  EXPECT_EQ(j.at("projection"), "orthographic");
  EXPECT_EQ(j.at("focal_point").size(), 3u);
  auto back = cameraFromJson(parsed(j.dump()));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->position, c.position);
  EXPECT_EQ(back->focalPoint, c.focalPoint);
  EXPECT_EQ(back->viewUp, c.viewUp);
  EXPECT_EQ(back->viewAngle, c.viewAngle);
  EXPECT_EQ(back->parallelScale, c.parallelScale);
  EXPECT_EQ(back->projection, c.projection);
}

TEST(SceneJsonTest, CameraMissingFieldsKeepTheDefaults) {
  Camera defaults;
  defaults.position = {5.0, 0.0, 0.0};
  defaults.parallelScale = 3.0;
  auto c = cameraFromJson(parsed(R"({"view_angle": 45})"), defaults);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->viewAngle, 45.0);
  EXPECT_EQ(c->position, defaults.position);
  EXPECT_EQ(c->parallelScale, 3.0);
  EXPECT_EQ(c->projection, Projection::Perspective);
  EXPECT_TRUE(cameraFromJson(json::object()));
}

TEST(SceneJsonTest, CameraErrorsNameTheField) {
  expectError(cameraFromJson(parsed(R"({"focal": [0, 0, 0]})")), "camera.focal: unknown field");
  expectError(cameraFromJson(parsed(R"({"view_up": [0, 1]})")), "camera.view_up: expected 3 numbers");
  expectError(cameraFromJson(parsed(R"({"view_up": [0, 1, 0, 0]})")), "camera.view_up: expected 3 numbers");
  expectError(cameraFromJson(parsed(R"({"position": [0, "1", 2]})")), "camera.position: expected 3 numbers");
  expectError(cameraFromJson(parsed(R"({"position": 3})")), "camera.position: expected 3 numbers");
  expectError(cameraFromJson(parsed(R"({"view_angle": "30"})")), "camera.view_angle: expected a finite number");
  expectError(cameraFromJson(parsed(R"({"view_angle": true})")), "camera.view_angle: expected a finite number");
  expectError(cameraFromJson(parsed(R"({"parallel_scale": null})")), "camera.parallel_scale");
  expectError(cameraFromJson(parsed(R"({"projection": "ortho"})")), "camera.projection");
  expectError(cameraFromJson(parsed(R"([1, 2, 3])")), "camera: expected an object");
  // Non-finite numbers built in code (JSON text cannot hold NaN).
  json j;
  j["focal_point"] = json::array({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0});
  expectError(cameraFromJson(j), "camera.focal_point: expected 3 numbers");
  // The parsed camera is validated as a whole.
  expectError(cameraFromJson(parsed(R"({"position": [1, 2, 3], "focal_point": [1, 2, 3]})")), "camera.focal_point");
  expectError(cameraFromJson(parsed(R"({"view_angle": 180})")), "camera.view_angle");
  expectError(cameraFromJson(parsed(R"({"view_up": [0, 0, 5]})")), "camera.view_up");
}

TransferFunction explicitTf() {
  TransferFunction tf;
  tf.mapping = Mapping::Log;
  tf.color = {{0.1, 0.0, 0.1, 0.2}, {1.0 / 3.0, 0.3, 0.4, 0.5}, {7.0, 1.0, 1.0, 1.0}};
  tf.opacity = {{0.05, 0.0}, {0.5, 0.25}, {9.0, 0.9}};
  return tf;
}

TEST(SceneJsonTest, TransferFunctionRoundTripsExactly) {
  const TransferFunction tf = explicitTf();
  auto back = transferFunctionFromJson(parsed(toJson(tf).dump()));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->mapping, tf.mapping);
  ASSERT_EQ(back->color.size(), tf.color.size());
  ASSERT_EQ(back->opacity.size(), tf.opacity.size());
  for (std::size_t i = 0; i < tf.color.size(); ++i) {
    EXPECT_EQ(back->color[i].value, tf.color[i].value);
    EXPECT_EQ(back->color[i].r, tf.color[i].r);
    EXPECT_EQ(back->color[i].g, tf.color[i].g);
    EXPECT_EQ(back->color[i].b, tf.color[i].b);
  }
  for (std::size_t i = 0; i < tf.opacity.size(); ++i) {
    EXPECT_EQ(back->opacity[i].value, tf.opacity[i].value);
    EXPECT_EQ(back->opacity[i].alpha, tf.opacity[i].alpha);
  }
}

TEST(SceneJsonTest, TransferFunctionFromAPreset) {
  auto tf = transferFunctionFromJson(parsed(R"({"preset": "cool-warm", "range": [-1, 3], "max_opacity": 0.5})"));
  ASSERT_TRUE(tf) << tf.error().message;
  const TransferFunction expected = *preset("cool-warm", -1.0, 3.0, 0.5);
  ASSERT_EQ(tf->color.size(), expected.color.size());
  for (std::size_t i = 0; i < expected.color.size(); ++i) {
    EXPECT_EQ(tf->color[i].value, expected.color[i].value);
    EXPECT_EQ(tf->color[i].g, expected.color[i].g);
  }
  EXPECT_EQ(tf->opacity.back().alpha, 0.5);
  EXPECT_EQ(tf->mapping, Mapping::Linear);

  // Explicit opacity points replace the preset's ramp.
  auto withOpacity = transferFunctionFromJson(
      parsed(R"({"preset": "grey", "range": [1, 100], "mapping": "log", "opacity": [[1, 0.5], [10, 0.0]]})"));
  ASSERT_TRUE(withOpacity) << withOpacity.error().message;
  EXPECT_EQ(withOpacity->mapping, Mapping::Log);
  ASSERT_EQ(withOpacity->opacity.size(), 2u);
  EXPECT_EQ(withOpacity->opacity[0].alpha, 0.5);
  EXPECT_NEAR(evaluate(*withOpacity, 10.0).r, 0.5, 1e-15);  // grey, halfway in log10

  // Inverted: the grey ramp runs white to black, the opacity as before.
  auto inverted = transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0, 4], "invert": true})"));
  ASSERT_TRUE(inverted) << inverted.error().message;
  EXPECT_NEAR(evaluate(*inverted, 1.0).r, 0.75, 1e-15);
  EXPECT_NEAR(evaluate(*inverted, 1.0).a, 0.25, 1e-15);
  auto upright = transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0, 4], "invert": false})"));
  ASSERT_TRUE(upright);
  EXPECT_NEAR(evaluate(*upright, 1.0).r, 0.25, 1e-15);
}

TEST(SceneJsonTest, TransferFunctionErrorsNameTheField) {
  const std::string w = "transfer_function.";
  expectError(transferFunctionFromJson(parsed(R"({"colour": []})")), w + "colour: unknown field");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0], [1, 1, 1]], "opacity": [[0, 1]]})")),
              w + "color[1]: expected [value, r, g, b]");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 1, 2]]})")),
              w + "opacity[0]: expected [value, alpha]");
  expectError(transferFunctionFromJson(parsed(R"({"color": {"a": 1}, "opacity": [[0, 1]]})")), w + "color:");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0]]})")), w + "opacity: missing");
  expectError(transferFunctionFromJson(parsed(R"({"opacity": [[0, 1]]})")), w + "color: missing");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 1]], "mapping": "ln"})")),
              w + "mapping:");
  // Sorted order is checked after parsing, naming the point.
  expectError(
      transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0], [1, 1, 1, 1]], "opacity": [[1, 0], [0, 1]]})")),
      w + "opacity[1]:");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 2, 0], [1, 1, 1, 1]], "opacity": [[0, 1]]})")),
              w + "color[0]:");
  // Preset form.
  expectError(transferFunctionFromJson(parsed(R"({"preset": "rainbow", "range": [0, 1]})")), w + "preset: 'rainbow'",
              ErrorCode::NotFound);
  expectError(transferFunctionFromJson(parsed(R"({"preset": 3, "range": [0, 1]})")), w + "preset:");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey"})")), w + "range: missing");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0]})")),
              w + "range: expected 2 numbers [lo, hi]");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [2, 1]})")), w + "range: [2, 1]");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0, 1], "mapping": "log"})")),
              w + "range:");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0, 1], "max_opacity": 2})")),
              w + "max_opacity: 2 is outside 0..1");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0, 1], "color": []})")), w + "color:");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 1]], "range": [0, 1]})")),
              w + "range: only allowed with a preset");
  expectError(transferFunctionFromJson(parsed(R"("viridis")")), "transfer_function: expected an object");
  expectError(transferFunctionFromJson(parsed(R"({"preset": "grey", "range": [0, 1], "invert": 1})")),
              w + "invert: expected true or false");
  expectError(transferFunctionFromJson(parsed(R"({"color": [[0, 0, 0, 0]], "opacity": [[0, 1]], "invert": true})")),
              w + "invert: only allowed with a preset");
}

TEST(SceneJsonTest, ParseJsonTextReportsThePosition) {
  auto bad = parseJsonText("{\"a\": 1,\n \"b\": }", "--camera");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::BadData);
  const std::string& msg = bad.error().message;
  EXPECT_EQ(msg.rfind("--camera: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("line 2"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("[json.exception"), std::string::npos) << msg;
  // A number beyond double's range is refused by the parser, not turned into infinity.
  auto huge = parseJsonText(R"({"view_angle": 1e999})", "--camera");
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().code, ErrorCode::BadData);
  EXPECT_NE(huge.error().message.find("1e999"), std::string::npos) << huge.error().message;
  auto good = parseJsonText(R"({"a": [1, 2]})", "x");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->at("a").size(), 2u);
}

}  // namespace
}  // namespace warpvis::render
