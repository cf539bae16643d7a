#include <warpvis/shaders/Program.h>
#include <warpvis/shaders/Shaders.h>

#include <array>
#include <vector>

namespace warpvis::shaders {

Result<gl::Program> buildProgram(std::string_view vertexFile, std::initializer_list<std::string_view> fragmentFiles,
                                 std::span<const gl::Define> fragmentDefines, std::string_view name) {
  auto vert = load(vertexFile);
  if (!vert) return vert.error();
  std::vector<gl::SourceFile> fragment;
  for (std::string_view file : fragmentFiles) {
    auto f = load(file);
    if (!f) return f.error();
    fragment.push_back({f->name, f->text});
  }
  const std::array<gl::SourceFile, 1> vertex{gl::SourceFile{vert->name, vert->text}};
  auto vs = gl::compileShader(GL_VERTEX_SHADER, {}, vertex);
  if (!vs) return vs.error();
  auto fs = gl::compileShader(GL_FRAGMENT_SHADER, fragmentDefines, fragment);
  if (!fs) return fs.error();
  const std::array<const gl::Shader*, 2> stages{&*vs, &*fs};
  return gl::linkProgram(stages, name);
}

}  // namespace warpvis::shaders
