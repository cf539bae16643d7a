#pragma once
// The one light of every lit render: a headlight (at the camera), two-sided Lambert diffuse and
// a Blinn-Phong highlight, as ParaView's default light kit reduces to for a single light. With
// the light at the eye the half vector is the view direction, so for a unit normal n and the
// unit direction to the eye v: lit = base · (ambient + diffuse · |n·v|) + specular · |n·v|^shininess.

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>

namespace warpvis::render {

struct Lighting {
  double ambient = 0.25;
  double diffuse = 0.75;
  double specular = 0.2;
  double shininess = 32.0;
};

inline constexpr Lighting kHeadlight{};

// `base` lit with normal direction `normal` (any length; 0: unlit) seen from unit direction
// `toEye`, each channel clamped to 1: sample.glsl's headlit, in double (the reference's).
inline glm::dvec3 headlit(const glm::dvec3& base, const glm::dvec3& normal, const glm::dvec3& toEye,
                          const Lighting& l = kHeadlight) {
  const double length = glm::length(normal);
  if (!(length > 0.0)) return base;
  const double d = std::abs(glm::dot(normal / length, toEye));
  const glm::dvec3 lit = base * (l.ambient + l.diffuse * d) + glm::dvec3(l.specular * std::pow(d, l.shininess));
  return glm::min(lit, glm::dvec3(1.0));
}

}  // namespace warpvis::render
