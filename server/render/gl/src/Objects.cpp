#include <warpvis/gl/Objects.h>

#include <string>

namespace warpvis::gl {
namespace {

GLuint createName(void (*create)(GLsizei, GLuint*)) {
  GLuint id = 0;
  create(1, &id);
  return id;
}

GLuint createTexture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return id;
}

const char* framebufferStatusName(GLenum status) {
  switch (status) {
    case GL_FRAMEBUFFER_COMPLETE: return "GL_FRAMEBUFFER_COMPLETE";
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    default: return "unknown framebuffer status";
  }
}

}  // namespace

Buffer::Buffer() : Name(createName(glCreateBuffers)) {}

void Buffer::storage(std::size_t bytes, const void* data, GLbitfield flags) {
  glNamedBufferStorage(id(), static_cast<GLsizeiptr>(bytes), data, flags);
}

void Buffer::subData(std::size_t offset, std::size_t bytes, const void* data) {
  glNamedBufferSubData(id(), static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
}

Texture::Texture(GLenum target) : Name(createTexture(target)), mTarget(target) {}

Renderbuffer::Renderbuffer(GLenum internalFormat, GLsizei width, GLsizei height)
    : Name(createName(glCreateRenderbuffers)) {
  glNamedRenderbufferStorage(id(), internalFormat, width, height);
}

Framebuffer::Framebuffer() : Name(createName(glCreateFramebuffers)) {}

void Framebuffer::attach(GLenum attachment, const Renderbuffer& rb) {
  glNamedFramebufferRenderbuffer(id(), attachment, GL_RENDERBUFFER, rb.id());
}

void Framebuffer::attach(GLenum attachment, const Texture& texture, GLint level) {
  glNamedFramebufferTexture(id(), attachment, texture.id(), level);
}

Result<void> Framebuffer::checkComplete() const {
  const GLenum status = glCheckNamedFramebufferStatus(id(), GL_FRAMEBUFFER);
  if (status == GL_FRAMEBUFFER_COMPLETE) return {};
  return makeError(ErrorCode::Internal, std::string("framebuffer ") + std::to_string(id()) +
                                            " is incomplete: " + framebufferStatusName(status));
}

VertexArray::VertexArray() : Name(createName(glCreateVertexArrays)) {}

Shader::Shader(GLenum stage) : Name(glCreateShader(stage)), mStage(stage) {}

Program::Program() : Name(glCreateProgram()) {}

GLint Program::uniformLocation(const char* name) const {
  return glGetUniformLocation(id(), name);
}

}  // namespace warpvis::gl
