// SPDX-License-Identifier: MIT
// Internal: the embedded 5x7 bitmap font used by DrawText. Not part of the public API.
#pragma once

#include <cstdint>

namespace vorton::render::detail {

constexpr int kGlyphCols = 5;    ///< Inked columns per glyph.
constexpr int kGlyphRows = 7;    ///< Inked rows per glyph.
constexpr int kCellWidth = 6;    ///< Advance per glyph (one blank column of spacing).
constexpr int kCellHeight = 10;  ///< Line height: 7 rows, 2 rows of descender, 1 blank row.

/// Seven row bitmasks for printable ASCII `c` (32..126; anything else maps to '?'). Bit 4 of each
/// row is the leftmost column, bit 0 the rightmost.
const uint8_t* GlyphRows(unsigned char c);

/// Rows to shift the glyph down when drawing (descenders: g, p, q, y by 2, j by 1; others 0).
int GlyphDrop(unsigned char c);

}  // namespace vorton::render::detail
