// plot.hpp - line plots rendered to PNG by gnuplot (Debian's gnuplot-nox,
// pngcairo terminal). gnuplot runs in a private temporary folder on data,
// script and image files with fixed names, so no file name ever enters the
// script; titles and labels enter it as single-quoted strings with control
// characters replaced, so they cannot end a command either.
#pragma once

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace slosh {

struct PlotError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct PlotSeries {
    std::string label;
    std::vector<double> x, y;
    std::string style = "lines";  // gnuplot "with" clause
};

struct PlotSpec {
    std::string title, xlabel, ylabel;
    std::vector<PlotSeries> series;
    double vline = std::numeric_limits<double>::quiet_NaN();  // dashed marker (e.g. motion end)
    int width = 1100, height = 500;
};

// Writes the PNG to `path` (typically a file staged by an OutputTransaction).
void plot_png(const std::string &path, const PlotSpec &spec);

}  // namespace slosh
