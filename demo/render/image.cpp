// SPDX-License-Identifier: MIT
// Image utilities. PNG I/O uses classic libpng with setjmp error recovery: libpng reports errors by
// calling our error callback, which records the message and longjmps back to the setjmp point. To
// keep that well-defined in C++, the functions that call setjmp hold no objects with destructors
// created after the setjmp (only PODs and pointers), and all C++ containers live in the caller.
#include "image.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "font5x7.h"

namespace vorton::render {
namespace {

void SetErr(std::string* err, const std::string& msg) {
    if (err) *err = msg;
}

// Collects the libpng error text so the caller can name it together with the path.
struct PngErrorState {
    char message[256];
};

[[noreturn]] void PngError(png_structp png, png_const_charp msg) {
    auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
    if (state) {
        std::snprintf(state->message, sizeof(state->message), "%s", msg ? msg : "unknown libpng error");
    }
    png_longjmp(png, 1);
}

void PngWarning(png_structp, png_const_charp) {
    // Warnings (e.g. unknown chunks when reading) are not failures; stay quiet.
}

// Returns true on success. `rows` must hold height pointers to top-down RGBA8 rows.
bool WritePngRows(std::FILE* fp, int width, int height, png_bytep* rows, PngErrorState* state) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, PngError, PngWarning);
    if (!png) {
        std::snprintf(state->message, sizeof(state->message), "png_create_write_struct failed");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        std::snprintf(state->message, sizeof(state->message), "png_create_info_struct failed");
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
                 PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

// Decodes a whole PNG to RGBA8. To avoid holding C++ objects across setjmp we decode straight into
// a malloc'ed buffer returned through *outBuf (caller frees it).
bool ReadPngRgba(std::FILE* fp, int* outW, int* outH, unsigned char** outBuf, PngErrorState* state) {
    *outBuf = nullptr;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, state, PngError, PngWarning);
    if (!png) {
        std::snprintf(state->message, sizeof(state->message), "png_create_read_struct failed");
        return false;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        std::snprintf(state->message, sizeof(state->message), "png_create_info_struct failed");
        return false;
    }
    // `volatile` because it is modified between setjmp and a possible longjmp.
    unsigned char* volatile buffer = nullptr;
    png_bytep* volatile rows = nullptr;
    if (setjmp(png_jmpbuf(png))) {
        std::free(rows);
        std::free(buffer);
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    png_init_io(png, fp);
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info);
    png_uint_32 h = png_get_image_height(png, info);
    int colorType = png_get_color_type(png, info);
    int bitDepth = png_get_bit_depth(png, info);
    // Normalise every PNG flavour to 8-bit RGBA.
    if (bitDepth == 16) png_set_strip_16(png);
    if (colorType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (colorType == PNG_COLOR_TYPE_GRAY && bitDepth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (colorType == PNG_COLOR_TYPE_GRAY || colorType == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (!(colorType & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS)) {
        png_set_filler(png, 0xFF, PNG_FILLER_AFTER);
    }
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 4u || w == 0 || h == 0 || w > 1u << 15 ||
        h > 1u << 15) {
        std::snprintf(state->message, sizeof(state->message), "unsupported PNG layout (%ux%u)", w, h);
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    buffer = static_cast<unsigned char*>(std::malloc(static_cast<size_t>(w) * h * 4u));
    rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * h));
    if (!buffer || !rows) {
        std::snprintf(state->message, sizeof(state->message), "out of memory");
        std::free(rows);
        std::free(buffer);
        png_destroy_read_struct(&png, &info, nullptr);
        return false;
    }
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = buffer + static_cast<size_t>(y) * w * 4u;
    png_read_image(png, rows);
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    std::free(rows);
    *outW = static_cast<int>(w);
    *outH = static_cast<int>(h);
    *outBuf = buffer;
    return true;
}

}  // namespace

Image MakeImage(int width, int height, Rgba fill) {
    Image img;
    if (width <= 0 || height <= 0) return img;
    img.width = width;
    img.height = height;
    img.rgba.resize(static_cast<size_t>(width) * height * 4u);
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
        img.rgba[i + 0] = fill.r;
        img.rgba[i + 1] = fill.g;
        img.rgba[i + 2] = fill.b;
        img.rgba[i + 3] = fill.a;
    }
    return img;
}

bool WritePng(const Image& image, const std::string& path, std::string* err) {
    if (image.empty() || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4u) {
        SetErr(err, "WritePng('" + path + "'): image is empty or rgba size does not match " +
                        std::to_string(image.width) + "x" + std::to_string(image.height));
        return false;
    }
    std::FILE* fp = std::fopen(path.c_str(), "wb");
    if (!fp) {
        SetErr(err, "WritePng: cannot open '" + path + "' for writing: " + std::strerror(errno));
        return false;
    }
    std::vector<png_bytep> rows(static_cast<size_t>(image.height));
    for (int y = 0; y < image.height; ++y) {
        // libpng's API takes non-const rows even for writing; it does not modify them.
        rows[static_cast<size_t>(y)] =
            const_cast<png_bytep>(image.rgba.data() + static_cast<size_t>(y) * image.width * 4u);
    }
    PngErrorState state{};
    bool ok = WritePngRows(fp, image.width, image.height, rows.data(), &state);
    // fclose flushes; a full disk can surface only here.
    bool closed = std::fclose(fp) == 0;
    if (!ok || !closed) {
        std::remove(path.c_str());  // Do not leave a truncated PNG behind.
        SetErr(err,
               "WritePng: failed writing '" + path + "': " +
                   (ok ? std::string("close failed: ") + std::strerror(errno) : std::string(state.message)));
        return false;
    }
    return true;
}

bool ReadPng(const std::string& path, Image* out, std::string* err) {
    if (!out) {
        SetErr(err, "ReadPng('" + path + "'): output image is null");
        return false;
    }
    std::FILE* fp = std::fopen(path.c_str(), "rb");
    if (!fp) {
        SetErr(err, "ReadPng: cannot open '" + path + "': " + std::strerror(errno));
        return false;
    }
    unsigned char sig[8] = {};
    if (std::fread(sig, 1, 8, fp) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
        std::fclose(fp);
        SetErr(err, "ReadPng: '" + path + "' is not a PNG file");
        return false;
    }
    std::rewind(fp);
    PngErrorState state{};
    int w = 0, h = 0;
    unsigned char* buf = nullptr;
    bool ok = ReadPngRgba(fp, &w, &h, &buf, &state);
    std::fclose(fp);
    if (!ok) {
        SetErr(err, "ReadPng: failed decoding '" + path + "': " + state.message);
        return false;
    }
    out->width = w;
    out->height = h;
    out->rgba.assign(buf, buf + static_cast<size_t>(w) * h * 4u);
    std::free(buf);
    return true;
}

uint64_t HashPixels(const Image& image) {
    uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
    for (uint8_t byte : image.rgba) {
        h ^= byte;
        h *= 1099511628211ull;  // FNV-1a 64 prime
    }
    return h;
}

double PixelVariance(const Image& image) {
    const size_t n = image.rgba.size() / 4;
    if (n == 0) return 0.0;
    // Two passes (mean, then squared deviations) avoid the cancellation of sum(x^2) - n*mean^2.
    auto lum = [&](size_t i) {
        const uint8_t* p = &image.rgba[i * 4];
        return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    };
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) sum += lum(i);
    const double mean = sum / static_cast<double>(n);
    double acc = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const double d = lum(i) - mean;
        acc += d * d;
    }
    return acc / static_cast<double>(n);
}

Image ComposePanels(const std::vector<Image>& panels, int cols) {
    if (panels.empty()) return Image{};
    const int n = static_cast<int>(panels.size());
    if (cols <= 0 || cols > n) cols = n;
    const int rowsCount = (n + cols - 1) / cols;
    int cellW = 0, cellH = 0;
    for (const Image& p : panels) {
        cellW = std::max(cellW, p.width);
        cellH = std::max(cellH, p.height);
    }
    Image out = MakeImage(cellW * cols, cellH * rowsCount, Rgba{0, 0, 0, 255});
    if (out.empty()) return out;
    for (int i = 0; i < n; ++i) {
        const Image& p = panels[static_cast<size_t>(i)];
        if (p.empty() || p.rgba.size() != static_cast<size_t>(p.width) * p.height * 4u) continue;
        const int ox = (i % cols) * cellW;
        const int oy = (i / cols) * cellH;
        for (int y = 0; y < p.height; ++y) {
            const uint8_t* src = p.rgba.data() + static_cast<size_t>(y) * p.width * 4u;
            uint8_t* dst = out.rgba.data() + (static_cast<size_t>(oy + y) * out.width + ox) * 4u;
            std::memcpy(dst, src, static_cast<size_t>(p.width) * 4u);
        }
    }
    return out;
}

namespace {

// Source-over blend of one pixel with 8-bit alpha, integer arithmetic so results are exact.
void BlendPixel(Image& img, int x, int y, Rgba c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    uint8_t* p = img.rgba.data() + (static_cast<size_t>(y) * img.width + x) * 4u;
    const int a = c.a, ia = 255 - c.a;
    p[0] = static_cast<uint8_t>((c.r * a + p[0] * ia + 127) / 255);
    p[1] = static_cast<uint8_t>((c.g * a + p[1] * ia + 127) / 255);
    p[2] = static_cast<uint8_t>((c.b * a + p[2] * ia + 127) / 255);
    p[3] = static_cast<uint8_t>(std::min(255, p[3] + (a * (255 - p[3]) + 127) / 255));
}

}  // namespace

void DrawText(Image& image, int x, int y, const std::string& text, Rgba colour, int scale) {
    if (image.empty() || image.rgba.size() != static_cast<size_t>(image.width) * image.height * 4u) return;
    scale = std::max(1, scale);
    int penX = x, penY = y;
    for (char ch : text) {
        if (ch == '\n') {
            penX = x;
            penY += detail::kCellHeight * scale;
            continue;
        }
        const uint8_t* rows = detail::GlyphRows(static_cast<unsigned char>(ch));
        const int drop = detail::GlyphDrop(static_cast<unsigned char>(ch)) * scale;
        for (int r = 0; r < detail::kGlyphRows; ++r) {
            for (int c = 0; c < detail::kGlyphCols; ++c) {
                if (!(rows[r] & (0x10 >> c))) continue;
                for (int sy = 0; sy < scale; ++sy) {
                    for (int sx = 0; sx < scale; ++sx) {
                        BlendPixel(image, penX + c * scale + sx, penY + drop + r * scale + sy, colour);
                    }
                }
            }
        }
        penX += detail::kCellWidth * scale;
    }
}

void DrawTextShadowed(Image& image, int x, int y, const std::string& text, Rgba colour, int scale) {
    scale = std::max(1, scale);
    DrawText(image, x + scale, y + scale, text, Rgba{0, 0, 0, static_cast<uint8_t>(colour.a * 3 / 4)}, scale);
    DrawText(image, x, y, text, colour, scale);
}

int TextWidth(const std::string& text, int scale) {
    scale = std::max(1, scale);
    int best = 0, cur = 0;
    for (char ch : text) {
        if (ch == '\n') {
            cur = 0;
            continue;
        }
        ++cur;
        best = std::max(best, cur);
    }
    return best * detail::kCellWidth * scale;
}

int TextHeight(const std::string& text, int scale) {
    if (text.empty()) return 0;
    scale = std::max(1, scale);
    int lines = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    return lines * detail::kCellHeight * scale;
}

}  // namespace vorton::render
