// trace_output.cpp - CSV and PNG output of height traces.
#include "trace_output.hpp"

#include <cstdio>


namespace slosh {

void write_trace_csv(std::ostream &out, const HeightTrace &tr)
{
    out << "t,eta";
    for (size_t m = 0; m < tr.mode.size(); ++m) out << ",eta_" << (m + 1);
    out << ",out_of_range\n";
    char buf[64];
    for (size_t i = 0; i < tr.t.size(); ++i) {
        std::snprintf(buf, sizeof buf, "%.6f,%.9g", tr.t[i], tr.eta[i]);
        out << buf;
        for (const auto &col : tr.mode) {
            std::snprintf(buf, sizeof buf, ",%.9g", col[i]);
            out << buf;
        }
        out << (out_of_range(tr, i) ? ",1\n" : ",0\n");
    }
}

PlotSpec trace_plot(const HeightTrace &tr, const std::string &title, bool per_mode)
{
    PlotSpec p;
    p.title = title;
    p.xlabel = "t [s]";
    p.ylabel = "sloshing height [mm]";
    p.vline = tr.motion_end;
    PlotSeries total{"eta (model)", tr.t, {}, "lines lw 2"};
    for (double e : tr.eta) total.y.push_back(e * 1e3);
    p.series.push_back(total);
    if (per_mode && tr.mode.size() > 1)
        for (size_t m = 0; m < tr.mode.size(); ++m) {
            PlotSeries s{"mode " + std::to_string(m + 1), tr.t, {}, "lines lw 1"};
            for (double e : tr.mode[m]) s.y.push_back(e * 1e3);
            p.series.push_back(s);
        }
    return p;
}

void write_trace_outputs(const HeightTrace &tr, std::ostream &csv, const std::string &png_file,
                         const std::string &title)
{
    write_trace_csv(csv, tr);
    if (!png_file.empty()) plot_png(png_file, trace_plot(tr, title, true));
}

}  // namespace slosh
