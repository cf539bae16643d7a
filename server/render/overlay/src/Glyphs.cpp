#include "Glyphs.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace warpvis::render::detail {
namespace {

// Where Debian (fonts-dejavu-core) and other distributions put DejaVu Sans.
const char* const kFontCandidates[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
};

struct Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  std::string error;  // set: no face could be loaded
  ~Face() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

Face& threadFace() {
  thread_local Face f = [] {
    Face out;
    if (FT_Init_FreeType(&out.library) != 0) {
      out.error = "scalar bar: FreeType could not start";
      return out;
    }
    std::vector<std::string> paths;
    if (const char* env = std::getenv("WARPVIS_FONT"); env && *env) {
      paths.push_back(env);
    } else {
      for (const char* p : kFontCandidates) paths.push_back(p);
    }
    for (const std::string& p : paths) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec)) continue;
      if (FT_New_Face(out.library, p.c_str(), 0, &out.face) == 0) return out;
      out.face = nullptr;
    }
    out.error = std::getenv("WARPVIS_FONT")
                    ? std::string("scalar bar: the font $WARPVIS_FONT (") + std::getenv("WARPVIS_FONT") +
                          ") is not a TrueType font FreeType can read"
                    : "scalar bar: no font found (install fonts-dejavu-core, or set WARPVIS_FONT to a .ttf file)";
    return out;
  }();
  return f;
}

// The next code point of UTF-8 text; malformed bytes read as U+FFFD.
char32_t nextCodePoint(std::string_view s, std::size_t& at) {
  const auto b = static_cast<unsigned char>(s[at++]);
  if (b < 0x80) return b;
  const int extra = b >= 0xf0 ? 3 : b >= 0xe0 ? 2 : b >= 0xc0 ? 1 : -1;
  if (extra < 0) return 0xfffd;
  char32_t c = b & (0x3f >> extra);
  for (int k = 0; k < extra; ++k) {
    if (at >= s.size() || (static_cast<unsigned char>(s[at]) & 0xc0) != 0x80) return 0xfffd;
    c = (c << 6) | (static_cast<unsigned char>(s[at++]) & 0x3f);
  }
  return c;
}

// Walks the glyphs of `text`; `draw` (may be null) gets each rendered glyph and its pen x.
Result<int> layout(std::string_view text, int pixels, const std::function<void(const FT_GlyphSlot, int)>& draw) {
  Face& f = threadFace();
  if (!f.face) return makeError(ErrorCode::Unavailable, f.error);
  if (FT_Set_Pixel_Sizes(f.face, 0, static_cast<FT_UInt>(std::max(pixels, 1))) != 0) {
    return makeError(ErrorCode::Internal, "scalar bar: the font has no " + std::to_string(pixels) + " px size");
  }
  int pen = 0;
  for (std::size_t at = 0; at < text.size();) {
    const char32_t c = nextCodePoint(text, at);
    if (FT_Load_Char(f.face, c, draw ? FT_LOAD_RENDER : FT_LOAD_DEFAULT) != 0) continue;  // a glyph it lacks
    if (draw) draw(f.face->glyph, pen);
    pen += static_cast<int>(f.face->glyph->advance.x >> 6);
  }
  return pen;
}

}  // namespace

Result<int> textWidth(std::string_view text, int pixels) {
  return layout(text, pixels, nullptr);
}

Result<int> drawText(image::Image& image, std::string_view text, int x, int baselineY, int pixels, Align align) {
  int start = x;
  if (align == Align::Right) {
    auto w = textWidth(text, pixels);
    if (!w) return w.error();
    start = x - *w;
  }
  return layout(text, pixels, [&](const FT_GlyphSlot g, int pen) {
    const FT_Bitmap& bm = g->bitmap;
    const int left = start + pen + g->bitmap_left, top = baselineY - g->bitmap_top;
    for (unsigned r = 0; r < bm.rows; ++r) {
      const int y = top + static_cast<int>(r);
      if (y < 0 || y >= image.height) continue;
      for (unsigned c = 0; c < bm.width; ++c) {
        const int px = left + static_cast<int>(c);
        if (px < 0 || px >= image.width) continue;
        const unsigned cover = bm.buffer[r * static_cast<unsigned>(bm.pitch) + c];
        if (cover == 0) continue;
        std::uint8_t* p = image.pixel(px, y);
        for (int ch = 0; ch < 3; ++ch)
          p[ch] = static_cast<std::uint8_t>((p[ch] * (255 - cover) + 255 * cover + 127) / 255);
      }
    }
  });
}

}  // namespace warpvis::render::detail
