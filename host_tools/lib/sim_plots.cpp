// sim_plots.cpp - tables and plots of a simulation run (see header).
#include "sim_plots.hpp"

#include <cstdio>

#include "motion_csv.hpp"
#include "plot.hpp"

namespace slosh {

namespace {

std::vector<double> column(const CsvTable &t, int c, double scale)
{
    std::vector<double> v;
    v.reserve(t.rows.size());
    for (const auto &r : t.rows) v.push_back(scale * r[static_cast<size_t>(c)]);
    return v;
}

}  // namespace

void write_sim_plots(OutputTransaction &txn, const std::string &what, const std::string &dir, const std::string &tables,
                     const std::array<JointRange, 6> &limits)
{
    const std::string names[3] = {"heights", "tracking", "joints"};
    CsvTable t[3];
    for (int i = 0; i < 3; ++i) {
        const std::string path = tables + "/" + names[i] + ".csv";
        const std::string text = read_text_file(path);
        t[i] = parse_numeric_csv(text, names[i] + ".csv");
        txn.stream(what, dir + "/" + names[i] + ".csv") << text;
    }
    PlotSpec h;
    h.title = "sloshing height: reference plant (actual arm motion) vs the controller's prediction (commanded)";
    h.xlabel = "t [s]";
    h.ylabel = "eta [mm]";
    const std::vector<double> th = column(t[0], 0, 1.0);
    for (size_t c = 1; c + 1 < t[0].header.size(); c += 2) {
        const std::string i = std::to_string((c + 1) / 2);
        h.series.push_back({"plant " + i, th, column(t[0], static_cast<int>(c), 1e3)});
        h.series.push_back({"predicted " + i, th, column(t[0], static_cast<int>(c + 1), 1e3), "lines dt 2"});
    }
    plot_png(txn.file(what, dir + "/heights.png"), h);
    PlotSpec k;
    k.title = "tracking error of the simulated arm (tray origin)";
    k.xlabel = "t [s]";
    k.ylabel = "position [mm], orientation [mrad]";
    const std::vector<double> tt = column(t[1], 0, 1.0);
    k.series.push_back({"position [mm]", tt, column(t[1], 1, 1e3)});
    k.series.push_back({"orientation [mrad]", tt, column(t[1], 2, 1e3)});
    plot_png(txn.file(what, dir + "/tracking.png"), k);
    PlotSpec j;
    j.title = "joint positions within their ranges (0 % and 100 %: the limits)";
    j.xlabel = "t [s]";
    j.ylabel = "(q - lo) / (hi - lo) [%]";
    const std::vector<double> tj = column(t[2], 0, 1.0);
    for (int n = 0; n < 6; ++n) {
        std::vector<double> v = column(t[2], 1 + n, 1.0);
        for (double &x : v) x = 100.0 * (x - limits[static_cast<size_t>(n)].lo) / (limits[static_cast<size_t>(n)].hi - limits[static_cast<size_t>(n)].lo);
        j.series.push_back({"q" + std::to_string(n + 1), tj, v});
    }
    plot_png(txn.file(what, dir + "/joints.png"), j);
}

}  // namespace slosh
