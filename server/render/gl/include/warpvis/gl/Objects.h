#pragma once
// Move-only RAII owners of GL object names, created with direct state access in the
// constructor and deleted in the destructor. All methods must run on the thread that holds the
// GL context. `NoCreate` gives an empty owner (id 0) to fill later by move assignment.

#include <warpvis/gl/Gl.h>

#include <cstddef>
#include <utility>

namespace warpvis::gl {

struct NoCreateT {
  explicit constexpr NoCreateT() = default;
};
inline constexpr NoCreateT NoCreate{};

namespace detail {

// Owns one GL name; Deleter is a stateless function object taking the name.
template <class Deleter>
class Name {
 public:
  Name() = default;
  explicit Name(GLuint id) : mId(id) {}
  Name(Name&& o) noexcept : mId(std::exchange(o.mId, 0)) {}
  Name& operator=(Name&& o) noexcept {
    if (this != &o) {
      reset();
      mId = std::exchange(o.mId, 0);
    }
    return *this;
  }
  Name(const Name&) = delete;
  Name& operator=(const Name&) = delete;
  ~Name() { reset(); }

  GLuint id() const { return mId; }
  explicit operator bool() const { return mId != 0; }
  // Gives up ownership without deleting (for interop); the caller deletes the name.
  GLuint release() { return std::exchange(mId, 0); }
  void reset() {
    if (mId != 0) Deleter{}(mId);
    mId = 0;
  }

 private:
  GLuint mId = 0;
};

struct DeleteBuffer {
  void operator()(GLuint id) const { glDeleteBuffers(1, &id); }
};
struct DeleteTexture {
  void operator()(GLuint id) const { glDeleteTextures(1, &id); }
};
struct DeleteFramebuffer {
  void operator()(GLuint id) const { glDeleteFramebuffers(1, &id); }
};
struct DeleteRenderbuffer {
  void operator()(GLuint id) const { glDeleteRenderbuffers(1, &id); }
};
struct DeleteVertexArray {
  void operator()(GLuint id) const { glDeleteVertexArrays(1, &id); }
};
struct DeleteShader {
  void operator()(GLuint id) const { glDeleteShader(id); }
};
struct DeleteProgram {
  void operator()(GLuint id) const { glDeleteProgram(id); }
};

}  // namespace detail

class Buffer : public detail::Name<detail::DeleteBuffer> {
 public:
  Buffer();
  explicit Buffer(NoCreateT) {}
  // Immutable storage of `bytes` (glNamedBufferStorage); `data` may be null.
  void storage(std::size_t bytes, const void* data, GLbitfield flags);
  void subData(std::size_t offset, std::size_t bytes, const void* data);
};

class Texture : public detail::Name<detail::DeleteTexture> {
 public:
  explicit Texture(GLenum target);
  explicit Texture(NoCreateT) {}
  Texture(Texture&& o) noexcept = default;
  Texture& operator=(Texture&& o) noexcept = default;
  GLenum target() const { return mTarget; }

 private:
  GLenum mTarget = 0;
};

class Renderbuffer : public detail::Name<detail::DeleteRenderbuffer> {
 public:
  // Allocates width×height storage of `internalFormat`.
  Renderbuffer(GLenum internalFormat, GLsizei width, GLsizei height);
  explicit Renderbuffer(NoCreateT) {}
};

class Framebuffer : public detail::Name<detail::DeleteFramebuffer> {
 public:
  Framebuffer();
  explicit Framebuffer(NoCreateT) {}
  void attach(GLenum attachment, const Renderbuffer& rb);
  void attach(GLenum attachment, const Texture& texture, GLint level = 0);
  // GL_FRAMEBUFFER_COMPLETE, or an error naming the incompleteness status.
  Result<void> checkComplete() const;
};

class VertexArray : public detail::Name<detail::DeleteVertexArray> {
 public:
  VertexArray();
  explicit VertexArray(NoCreateT) {}
};

class Shader : public detail::Name<detail::DeleteShader> {
 public:
  explicit Shader(GLenum stage);
  explicit Shader(NoCreateT) {}
  Shader(Shader&& o) noexcept = default;
  Shader& operator=(Shader&& o) noexcept = default;
  GLenum stage() const { return mStage; }

 private:
  GLenum mStage = 0;
};

class Program : public detail::Name<detail::DeleteProgram> {
 public:
  Program();
  explicit Program(NoCreateT) {}
  // Location of a uniform, -1 when absent (e.g. optimised out by the compiler).
  GLint uniformLocation(const char* name) const;
};

}  // namespace warpvis::gl
