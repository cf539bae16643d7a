#pragma once
// A scalar bar burned into a frame (Scene::scalarBar): a translucent box at the right edge with
// the field's name, the transfer function's colours from lo (bottom) to hi (top) and tick values
// at round numbers, the range's ends labelled too — the browser's scalarbar.js, for images a
// script or a simulation saves. Sizes follow the image height, so a 4K frame gets a legible bar.
// Text is FreeType-rendered from a TrueType font: $WARPVIS_FONT, else DejaVu Sans
// (fonts-dejavu-core).

#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>
#include <warpvis/render/TransferFunction.h>

#include <string>
#include <vector>

namespace warpvis::render {

// Round tick values inside [lo, hi]: multiples of 1, 2 or 5 × a power of ten, about `count` of
// them; under log mapping (lo > 0) the powers of ten, with their 2 and 5 multiples over at most
// two decades.
std::vector<double> scalarBarTicks(double lo, double hi, Mapping mapping, int count = 5);

// A tick label as the browser writes it: 5 significant digits, exponent form below 1e-3 and from
// 1e5 on ("0.25", "1.2346e+05").
std::string formatTickValue(double v);

// Where the parts of a bar were drawn (for tests and callers that place more next to it).
struct ScalarBarLayout {
  int boxX = 0, boxY = 0, boxWidth = 0, boxHeight = 0;
  int barX = 0, barTop = 0, barWidth = 0, barBottom = 0;  // the colour ramp: rows barTop..barBottom
  struct Tick {
    double value;
    std::string label;
    int y;
  };
  std::vector<Tick> ticks;  // ascending values
};

// Draws the bar into `image`. Fails naming what is missing (no usable font) or wrong (an image
// too small for a bar: under 64 pixels high or 48 wide), leaving the image untouched.
Result<ScalarBarLayout> drawScalarBar(image::Image& image, const TransferFunction& tf, const std::string& title);

}  // namespace warpvis::render
