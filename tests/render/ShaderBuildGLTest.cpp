#include <warpvis/core/Log.h>
#include <warpvis/gl/ShaderBuild.h>

#include "GlTestContext.h"

#include <gtest/gtest.h>

#include <array>

namespace warpvis::gl {
namespace {

// The shared context logs GL debug messages; a failing compile is expected here, so keep the
// driver's copy of the log out of the test output.
class QuietLog {
 public:
  QuietLog() : mOld(log::level()) { log::setLevel(log::Level::Off); }
  ~QuietLog() { log::setLevel(mOld); }

 private:
  log::Level mOld;
};

TEST(ShaderBuildTest, ComposeSourcePutsVersionThenDefinesThenNumberedFiles) {
  const std::array<Define, 2> defines{Define{"USE_STENCIL"}, Define{"STEPS", "64"}};
  const std::array<SourceFile, 2> files{SourceFile{"a.glsl", "float a() { return 1.0; }"},
                                        SourceFile{"b.frag", "void main() {}\n"}};
  EXPECT_EQ(composeSource(defines, files),
            "#version 450 core\n#define USE_STENCIL 1\n#define STEPS 64\n"
            "#line 1 1\nfloat a() { return 1.0; }\n#line 1 2\nvoid main() {}\n");
}

TEST(ShaderBuildGLTest, CompilesAndLinksAValidProgram) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  const std::array<SourceFile, 1> vs{SourceFile{"v.vert", "void main() { gl_Position = vec4(0.0); }"}};
  const std::array<SourceFile, 1> fs{SourceFile{"f.frag", "out vec4 c; uniform float k; void main() { c = vec4(k); }"}};
  auto v = compileShader(GL_VERTEX_SHADER, {}, vs);
  auto f = compileShader(GL_FRAGMENT_SHADER, {}, fs);
  ASSERT_TRUE(v) << v.error().message;
  ASSERT_TRUE(f) << f.error().message;
  const std::array<const Shader*, 2> stages{&*v, &*f};
  auto p = linkProgram(stages, "valid");
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_GE(p->uniformLocation("k"), 0);
  EXPECT_EQ(p->uniformLocation("absent"), -1);
}

TEST(ShaderBuildGLTest, SyntaxErrorCarriesTheLogAndTheFileName) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  QuietLog quiet;
  const std::array<SourceFile, 2> files{
      SourceFile{"shaders/common.glsl", "float ok() { return 1.0; }\n"},
      SourceFile{"shaders/broken.frag", "out vec4 c;\nvoid main() {\n  c = vec4(1.0)\n}\n"}};
  auto s = compileShader(GL_FRAGMENT_SHADER, {}, files);
  ASSERT_FALSE(s);
  const std::string& m = s.error().message;
  EXPECT_EQ(s.error().code, ErrorCode::BadData);
  EXPECT_NE(m.find("compiling the fragment shader from shaders/common.glsl shaders/broken.frag failed"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("2 = shaders/broken.frag"), std::string::npos) << m;
  EXPECT_NE(m.find("error"), std::string::npos) << m;  // the driver's log itself
  // The error is reported in source string 2 (the broken file), at line 3 or 4 of it.
  EXPECT_TRUE(m.find("2:3") != std::string::npos || m.find("2:4") != std::string::npos ||
              m.find("2(3)") != std::string::npos || m.find("2(4)") != std::string::npos)
      << m;
}

TEST(ShaderBuildGLTest, LinkErrorCarriesTheLog) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  QuietLog quiet;
  // The fragment stage reads a varying the vertex stage never writes.
  const std::array<SourceFile, 1> vs{SourceFile{"v.vert", "void main() { gl_Position = vec4(0.0); }"}};
  const std::array<SourceFile, 1> fs{
      SourceFile{"f.frag", "in vec3 missingVarying; out vec4 c; void main() { c = vec4(missingVarying, 1.0); }"}};
  auto v = compileShader(GL_VERTEX_SHADER, {}, vs);
  auto f = compileShader(GL_FRAGMENT_SHADER, {}, fs);
  ASSERT_TRUE(v && f);
  const std::array<const Shader*, 2> stages{&*v, &*f};
  auto p = linkProgram(stages, "mismatched");
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("linking program 'mismatched' failed"), std::string::npos);
  EXPECT_NE(p.error().message.find("missingVarying"), std::string::npos) << p.error().message;
}

TEST(ShaderBuildGLTest, DefinesSelectCodePaths) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  // Without the define the #error fires; with it the shader compiles: the variant mechanism works.
  const std::array<SourceFile, 1> fs{SourceFile{
      "f.frag", "#ifndef FEATURE\n#error FEATURE required\n#endif\nout vec4 c; void main() { c = vec4(1.0); }"}};
  {
    QuietLog quiet;
    EXPECT_FALSE(compileShader(GL_FRAGMENT_SHADER, {}, fs));
  }
  const std::array<Define, 1> d{Define{"FEATURE"}};
  EXPECT_TRUE(compileShader(GL_FRAGMENT_SHADER, d, fs));
}

}  // namespace
}  // namespace warpvis::gl
