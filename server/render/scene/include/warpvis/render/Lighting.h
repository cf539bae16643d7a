#pragma once
// The one light of every lit render: a headlight (at the camera), two-sided Lambert diffuse and
// a Blinn-Phong highlight, as ParaView's default light kit reduces to for a single light. With
// the light at the eye the half vector is the view direction, so for a unit normal n and the
// unit direction to the eye v: lit = base · (ambient + diffuse · |n·v|) + specular · |n·v|^shininess.

namespace warpvis::render {

struct Lighting {
  double ambient = 0.25;
  double diffuse = 0.75;
  double specular = 0.2;
  double shininess = 32.0;
};

inline constexpr Lighting kHeadlight{};

}  // namespace warpvis::render
