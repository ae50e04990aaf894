// image_io.hpp - PNG files of rendered frames, and contact sheets.
#pragma once

#include <string>
#include <vector>

#include "image.hpp"

namespace slosh::sim {

// Throws std::runtime_error naming the path when the file cannot be written/read.
void write_png(const std::string &path, const Image &img);
Image read_png(const std::string &path);  // 8-bit RGB or RGBA (alpha dropped)

// Frames scaled down by an integer box filter to at most `tile_width` wide
// and tiled `columns` per row on a white sheet, 4 px gaps.
Image contact_sheet(const std::vector<Image> &frames, int columns, int tile_width);

}  // namespace slosh::sim
