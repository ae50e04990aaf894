// image.hpp - an 8-bit RGB image, top row first (what the renderer returns
// and the virtual camera reads).
#pragma once

#include <cstdint>
#include <vector>

namespace slosh::sim {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3, row 0 at the top

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgb(static_cast<size_t>(w) * static_cast<size_t>(h) * 3, 0) {}
    const std::uint8_t *at(int col, int row) const { return &rgb[(static_cast<size_t>(row) * static_cast<size_t>(width) + static_cast<size_t>(col)) * 3]; }
    std::uint8_t *at(int col, int row) { return &rgb[(static_cast<size_t>(row) * static_cast<size_t>(width) + static_cast<size_t>(col)) * 3]; }
    bool operator==(const Image &o) const { return width == o.width && height == o.height && rgb == o.rgb; }
};

}  // namespace slosh::sim
