#pragma once
// Text into an RGBA image with FreeType: one face per thread (FreeType objects are not shared
// across threads), loaded on first use from $WARPVIS_FONT or DejaVu Sans.

#include <warpvis/core/Result.h>
#include <warpvis/image/Image.h>

#include <string_view>

namespace warpvis::render::detail {

enum class Align { Left, Right };

// Writes `text` (UTF-8) in white at `pixels` em size, its baseline at y, starting (Left) or
// ending (Right) at x, blended by glyph coverage over what is there. Returns the width drawn.
Result<int> drawText(image::Image& image, std::string_view text, int x, int baselineY, int pixels, Align align);

// The width `text` would take.
Result<int> textWidth(std::string_view text, int pixels);

}  // namespace warpvis::render::detail
