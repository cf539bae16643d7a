#include <warpvis/gl/Objects.h>

#include "GlTestContext.h"

#include <gtest/gtest.h>

namespace warpvis::gl {
namespace {

// glIs* answers true only for names that exist as objects, so it tells a deleted name apart.
template <class T, class Make>
void expectReleasedAfterScope(Make make, GLboolean (*isObject)(GLuint)) {
  GLuint id = 0;
  {
    T object = make();
    id = object.id();
    ASSERT_NE(id, 0u);
    EXPECT_TRUE(isObject(id));
  }
  EXPECT_FALSE(isObject(id));
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

TEST(GlObjectsGLTest, EveryWrapperDeletesItsName) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  expectReleasedAfterScope<Buffer>([] { return Buffer(); }, glIsBuffer);
  expectReleasedAfterScope<Texture>([] { return Texture(GL_TEXTURE_3D); }, glIsTexture);
  expectReleasedAfterScope<Framebuffer>([] { return Framebuffer(); }, glIsFramebuffer);
  expectReleasedAfterScope<Renderbuffer>([] { return Renderbuffer(GL_RGBA8, 4, 4); }, glIsRenderbuffer);
  expectReleasedAfterScope<VertexArray>([] { return VertexArray(); }, glIsVertexArray);
  expectReleasedAfterScope<Shader>([] { return Shader(GL_FRAGMENT_SHADER); }, glIsShader);
  expectReleasedAfterScope<Program>([] { return Program(); }, glIsProgram);
}

TEST(GlObjectsGLTest, MoveHandsOverAndEmptiesTheSource) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  Texture a(GL_TEXTURE_3D);
  const GLuint id = a.id();
  Texture b = std::move(a);
  EXPECT_EQ(a.id(), 0u);  // NOLINT(bugprone-use-after-move): checking the moved-from state is the point
  EXPECT_EQ(b.id(), id);
  EXPECT_EQ(b.target(), static_cast<GLenum>(GL_TEXTURE_3D));

  Texture c(NoCreate);
  EXPECT_EQ(c.id(), 0u);
  c = std::move(b);
  EXPECT_EQ(c.id(), id);
  EXPECT_TRUE(glIsTexture(id));

  // Move-assigning over an owner deletes what it held.
  Texture d(GL_TEXTURE_2D);
  const GLuint old = d.id();
  d = std::move(c);
  EXPECT_FALSE(glIsTexture(old));
  EXPECT_EQ(d.id(), id);
}

TEST(GlObjectsGLTest, ReleaseKeepsTheNameAlive) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  GLuint id = 0;
  {
    Buffer b;
    b.storage(64, nullptr, GL_DYNAMIC_STORAGE_BIT);
    id = b.release();
    EXPECT_EQ(b.id(), 0u);
  }
  EXPECT_TRUE(glIsBuffer(id));
  glDeleteBuffers(1, &id);
}

TEST(GlObjectsGLTest, BufferStorageAndSubDataRoundTrip) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  Buffer b;
  const std::uint32_t init[4] = {1, 2, 3, 4};
  b.storage(sizeof init, init, GL_DYNAMIC_STORAGE_BIT);
  const std::uint32_t patch = 99;
  b.subData(8, sizeof patch, &patch);
  std::uint32_t back[4] = {};
  glGetNamedBufferSubData(b.id(), 0, sizeof back, back);
  EXPECT_EQ(back[0], 1u);
  EXPECT_EQ(back[1], 2u);
  EXPECT_EQ(back[2], 99u);
  EXPECT_EQ(back[3], 4u);
  EXPECT_TRUE(checkError("buffer round trip"));
}

TEST(GlObjectsGLTest, IncompleteFramebufferSaysWhy) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  Framebuffer fbo;
  auto r = fbo.checkComplete();
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT"), std::string::npos)
      << r.error().message;
}

TEST(GlObjectsGLTest, CheckErrorNamesThePendingError) {
  WARPVIS_REQUIRE_GL_CONTEXT();
  glEnable(0x1234);  // not a capability: GL_INVALID_ENUM
  auto r = checkError("enabling nonsense");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, "enabling nonsense: GL_INVALID_ENUM");
  EXPECT_TRUE(checkError("after draining"));
}

}  // namespace
}  // namespace warpvis::gl
