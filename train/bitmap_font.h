// A 5x7 pixel font (digits, lower-case letters — upper case is drawn as lower case — and . - _ : / ( ) = + %) for
// the labels of train/plot.h; an unknown character is drawn as a box.
#pragma once
#include <array>
#include <cstdint>
#include <string>

namespace sfa::train {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
// Row r of the glyph: bit (4 - c) set = pixel (c, r) on.
std::array<uint8_t, kGlyphHeight> glyph_rows(char c);

}  // namespace sfa::train
