#include <warpvis/core/Log.h>
#include <warpvis/egl/EglContext.h>
#include <warpvis/gl/Gl.h>

#include "GlTestContext.h"

#include <EGL/egl.h>
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

namespace warpvis::egl {
namespace {

TEST(EglContextGLTest, CreatesAnOpenGL45CoreContext) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const ContextInfo& info = test::sharedGlContext()->info();
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 45);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  EXPECT_FALSE(info.glRenderer.empty());
  EXPECT_NE(info.glVersion.find("Core Profile"), std::string::npos) << info.glVersion;
  EXPECT_EQ(info.platform, "device");
  EXPECT_NE(info.summary().find(info.glRenderer), std::string::npos);
}

TEST(EglContextGLTest, EnumeratesTheDeviceItChose) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto devices = enumerateDevices();
  ASSERT_TRUE(devices) << devices.error().message;
  ASSERT_FALSE(devices->empty());
  const int chosen = test::sharedGlContext()->info().device.index;
  ASSERT_GE(chosen, 0);
  ASSERT_LT(chosen, static_cast<int>(devices->size()));
  EXPECT_EQ((*devices)[static_cast<size_t>(chosen)].index, chosen);
}

TEST(EglContextGLTest, AutoPrefersHardwareWhenThereIsOne) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto devices = enumerateDevices();
  ASSERT_TRUE(devices);
  bool anyHardware = false;
  for (const DeviceInfo& d : *devices) anyHardware |= d.kind == DeviceKind::Hardware;
  const ContextInfo& info = test::sharedGlContext()->info();
  if (anyHardware) {
    EXPECT_EQ((*devices)[static_cast<size_t>(info.device.index)].kind, DeviceKind::Hardware);
  } else {
    // Only Mesa's software device: the context must be llvmpipe (the CI machine's case).
    EXPECT_TRUE(info.isSoftware());
    EXPECT_NE(info.glRenderer.find("llvmpipe"), std::string::npos) << info.glRenderer;
  }
}

TEST(EglContextGLTest, ForcedSoftwareGivesLlvmpipe) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  ContextOptions o;
  o.device.mode = DeviceSelection::Mode::Software;
  auto ctx = Context::create(o);
  ASSERT_TRUE(ctx) << ctx.error().message;
  EXPECT_TRUE(ctx->info().isSoftware());
  EXPECT_NE(ctx->info().glRenderer.find("llvmpipe"), std::string::npos) << ctx->info().glRenderer;
  ctx = makeError(ErrorCode::Internal, "drop");  // destroy; the shared context must still work
  ASSERT_TRUE(test::sharedGlContext()->makeCurrent());
  GLint major = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  EXPECT_GE(major, 4);
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST(EglContextGLTest, AnIndexBeyondTheDevicesIsNotFound) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  ContextOptions o;
  o.device.mode = DeviceSelection::Mode::Index;
  o.device.index = 99;
  auto ctx = Context::create(o);
  ASSERT_FALSE(ctx);
  EXPECT_EQ(ctx.error().code, ErrorCode::NotFound);
  EXPECT_NE(ctx.error().message.find("no EGL device matches '99'"), std::string::npos) << ctx.error().message;
  ASSERT_TRUE(test::sharedGlContext()->makeCurrent());
}

TEST(EglContextGLTest, GlDebugOutputReachesTheLogger) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  ASSERT_TRUE(test::sharedGlContext()->info().debugOutput);
  std::mutex m;
  std::vector<std::string> lines;
  const log::Level oldLevel = log::level();
  log::setLevel(log::Level::Trace);
  auto oldSink = log::setSink([&](log::Level, std::string_view msg) {
    std::lock_guard lock(m);
    lines.emplace_back(msg);
  });
  const std::string text = "warpvis debug-output probe";
  glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 77, GL_DEBUG_SEVERITY_NOTIFICATION,
                       static_cast<GLsizei>(text.size()), text.c_str());
  glBindTexture(GL_TEXTURE_2D, 0xdeadbeefu);  // an API error the driver reports
  glGetError();
  log::setSink(oldSink);
  log::setLevel(oldLevel);
  bool sawProbe = false, sawError = false;
  for (const std::string& l : lines) {
    sawProbe |= l.find("GL application other #77: " + text) != std::string::npos;
    sawError |= l.find("GL api error") != std::string::npos;
  }
  EXPECT_TRUE(sawProbe);
  EXPECT_TRUE(sawError);
}

TEST(EglContextGLTest, MoveTransfersOwnership) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  auto ctx = Context::create({});
  ASSERT_TRUE(ctx);
  const EGLContext raw = eglGetCurrentContext();
  Context moved = std::move(*ctx);
  EXPECT_EQ(eglGetCurrentContext(), raw);  // moving does not touch what is current
  ASSERT_TRUE(moved.makeCurrent());
  moved.releaseCurrent();
  EXPECT_EQ(eglGetCurrentContext(), EGL_NO_CONTEXT);
  ASSERT_TRUE(test::sharedGlContext()->makeCurrent());
}

}  // namespace
}  // namespace warpvis::egl
