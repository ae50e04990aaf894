// image_io.cpp - PNG through libpng, contact sheets (see header).
#include "image_io.hpp"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace slosh::sim {

namespace {

struct File {
    std::FILE *f;
    ~File()
    {
        if (f) std::fclose(f);
    }
};

}  // namespace

void write_png(const std::string &path, const Image &img)
{
    if (img.width <= 0 || img.height <= 0 || img.rgb.size() != static_cast<size_t>(img.width) * img.height * 3)
        throw std::runtime_error("png: " + path + ": empty or inconsistent image");
    File file{std::fopen(path.c_str(), "wb")};
    if (!file.f) throw std::runtime_error("png: cannot write " + path);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw std::runtime_error("png: out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw std::runtime_error("png: error writing " + path);
    }
    png_init_io(png, file.f);
    png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3);
    png_write_info(png, info);
    for (int r = 0; r < img.height; ++r) png_write_row(png, const_cast<png_bytep>(img.at(0, r)));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(file.f) != 0) throw std::runtime_error("png: error writing " + path);
}

Image read_png(const std::string &path)
{
    File file{std::fopen(path.c_str(), "rb")};
    if (!file.f) throw std::runtime_error("png: cannot read " + path);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw std::runtime_error("png: out of memory");
    }
    Image img;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw std::runtime_error("png: " + path + " is not a readable PNG");
    }
    png_init_io(png, file.f);
    png_read_info(png, info);
    const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    const int type = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
    if (w == 0 || h == 0 || w > 16384 || h > 16384 || depth != 8 || (type != PNG_COLOR_TYPE_RGB && type != PNG_COLOR_TYPE_RGBA)) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw std::runtime_error("png: " + path + " is not an 8-bit RGB(A) image");
    }
    if (type == PNG_COLOR_TYPE_RGBA) png_set_strip_alpha(png);
    png_read_update_info(png, info);
    img = Image(static_cast<int>(w), static_cast<int>(h));
    for (png_uint_32 r = 0; r < h; ++r) png_read_row(png, img.at(0, static_cast<int>(r)), nullptr);
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return img;
}

Image contact_sheet(const std::vector<Image> &frames, int columns, int tile_width)
{
    if (frames.empty() || columns < 1 || tile_width < 8) throw std::invalid_argument("contact sheet: no frames or bad layout");
    const int fw = frames[0].width, fh = frames[0].height;
    const int k = std::max(1, (fw + tile_width - 1) / tile_width);
    const int tw = fw / k, th = fh / k, gap = 4;
    const int n = static_cast<int>(frames.size()), rows = (n + columns - 1) / columns;
    const int cols = std::min(columns, n);
    Image sheet(cols * tw + (cols + 1) * gap, rows * th + (rows + 1) * gap);
    std::fill(sheet.rgb.begin(), sheet.rgb.end(), 255);
    for (int f = 0; f < n; ++f) {
        const Image &img = frames[static_cast<size_t>(f)];
        if (img.width != fw || img.height != fh) throw std::invalid_argument("contact sheet: frames differ in size");
        const int x0 = gap + (f % columns) * (tw + gap), y0 = gap + (f / columns) * (th + gap);
        for (int y = 0; y < th; ++y)
            for (int x = 0; x < tw; ++x)
                for (int c = 0; c < 3; ++c) {
                    int sum = 0;
                    for (int dy = 0; dy < k; ++dy)
                        for (int dx = 0; dx < k; ++dx) sum += img.at(x * k + dx, y * k + dy)[c];
                    sheet.at(x0 + x, y0 + y)[c] = static_cast<std::uint8_t>((sum + k * k / 2) / (k * k));
                }
    }
    return sheet;
}

}  // namespace slosh::sim
