#pragma once
// Front-to-back compositing of ray samples, the one definition the GPU shaders and the CPU
// reference renderer both follow (the shader is a transcription of these lines):
//
//   for each sample k in order along the ray, skipped when it is outside the grid:
//     (rgb, a) = transfer function at the sample's value
//     alpha    = 1 - (1 - a)^(h / opacityUnitDistance)          (correctOpacity)
//     C += (1 - A) · alpha · rgb;   A += (1 - A) · alpha
//     stop when A ≥ kEarlyTerminationAlpha                        (early ray termination)
//   pixel.rgb = C + (1 - A) · background.rgb;  pixel.a = A + (1 - A) · background.a
//   and each component becomes a byte as image::toUnorm8 does (round(clamp(c)·255)).

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace warpvis::render {

// Where a ray stops: the rest of the ray can add at most 1 % of a full colour. The reference
// renderer stops at the same threshold, so the two renderers composite the same samples.
inline constexpr double kEarlyTerminationAlpha = 0.99;

struct Accumulator {
  glm::dvec3 color{0.0};
  double alpha = 0.0;

  bool done() const { return alpha >= kEarlyTerminationAlpha; }
  void add(const glm::dvec3& rgb, double sampleAlpha) {
    const double w = (1.0 - alpha) * sampleAlpha;
    color += w * rgb;
    alpha += w;
  }
  glm::dvec4 over(const glm::dvec4& background) const {
    return {color + (1.0 - alpha) * glm::dvec3(background), alpha + (1.0 - alpha) * background.a};
  }
};

}  // namespace warpvis::render
