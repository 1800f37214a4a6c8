// A 5x7 pixel font (digits, lower-case letters — upper case is drawn as lower case — and . - _ : / ( ) = + %) for
// labels in images (training curves, inference pictures); an unknown character is drawn as a box.
#pragma once
#include <array>
#include <cstdint>
#include <string>

#include "core/image.h"

namespace sfa::core {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
// Row r of the glyph: bit (4 - c) set = pixel (c, r) on.
std::array<uint8_t, kGlyphHeight> glyph_rows(char c);

// Draws `text` with its top-left corner at (x, y), each font pixel a `scale` x `scale` square, one blank font
// column between characters (so a character advances (kGlyphWidth + 1) * scale pixels).
void draw_text(Image& image, int x, int y, const std::string& text, const Rgb8& colour, int scale);

}  // namespace sfa::core
