// SPDX-License-Identifier: MIT
// CPU-side RGBA8 images for the demo renderer: PNG I/O, hashing, statistics, panel composition and a
// tiny embedded bitmap font. Nothing here needs a GL context, so tests can use it on decoded files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vorton::render {

/// 8-bit RGBA colour (straight, not premultiplied alpha).
struct Rgba {
    uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// Top-down (row 0 is the top row), tightly packed RGBA8 image: rgba.size() == width * height * 4.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;

    bool empty() const { return width <= 0 || height <= 0; }
};

/// An image of the given size filled with one colour (0x0 if either size is not positive).
Image MakeImage(int width, int height, Rgba fill);

/// Writes an 8-bit RGBA PNG. Returns false and sets *err (naming the path) on any failure, including
/// an unwritable path or an inconsistent image; never aborts. `err` may be null.
bool WritePng(const Image& image, const std::string& path, std::string* err);

/// Reads any PNG (palette, grey, 16-bit, with or without alpha) and converts it to RGBA8.
/// Returns false and sets *err (naming the path) on failure. `err` may be null.
bool ReadPng(const std::string& path, Image* out, std::string* err);

/// FNV-1a 64-bit hash over the rgba bytes (width/height are not mixed in). Used as a cheap
/// "same pixels" fingerprint in determinism tests.
uint64_t HashPixels(const Image& image);

/// Population variance of the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (in 0..255 units).
/// A blank frame gives ~0, so tests use it to detect "nothing was drawn".
double PixelVariance(const Image& image);

/// Lays the panels out on a grid with `cols` columns (cols <= 0 means one row), row-major. Every cell
/// has the size of the largest panel; panels sit at the top-left of their cell, gaps are opaque black.
Image ComposePanels(const std::vector<Image>& panels, int cols);

/// Draws ASCII text (32..126; other bytes show as '?', '\n' starts a new line) with the embedded 5x7
/// font. Each glyph occupies a 6x10 cell (7 rows, 2 rows for descenders, 1 row spacing) times
/// `scale` (>= 1). (x, y) is the top-left corner of the first cell; pixels outside the image are
/// clipped. `colour.a` blends the text over the image.
void DrawText(Image& image, int x, int y, const std::string& text, Rgba colour, int scale);

/// Same as DrawText but first draws a 1-cell-pixel dark drop shadow so the text reads on any background.
void DrawTextShadowed(Image& image, int x, int y, const std::string& text, Rgba colour, int scale);

/// Width/height in pixels that DrawText would cover for `text` at `scale` (widest line, line count).
int TextWidth(const std::string& text, int scale);
int TextHeight(const std::string& text, int scale);

}  // namespace vorton::render
