// plot.cpp - gnuplot driver (see header).
#include "plot.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "atomic_file.hpp"

extern char **environ;

namespace slosh {
namespace {

std::string quote(const std::string &s)
{
    std::string out = "'";
    for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
    return out + "'";
}

std::string temp_name(const std::string &base, const char *suffix)
{
    return base + ".plot." + std::to_string(static_cast<long>(::getpid())) + suffix;
}

}  // namespace

void plot_png(const std::string &path, const PlotSpec &spec)
{
    if (spec.series.empty()) throw PlotError("plot: no data series");
    const std::string data = temp_name(path, ".dat"), script = temp_name(path, ".gp"),
                      png = temp_name(path, ".png");
    struct Cleanup {
        std::vector<std::string> files;
        ~Cleanup()
        {
            for (auto &f : files) std::remove(f.c_str());
        }
    } cleanup{{data, script, png}};
    {
        std::ofstream d(data);
        d.precision(9);
        for (const auto &s : spec.series) {
            for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
                if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) d << s.x[i] << ' ' << s.y[i] << '\n';
            d << "\n\n";  // gnuplot data-set separator
        }
        if (!d) throw PlotError(path + ": cannot write plot data");
    }
    {
        std::ofstream g(script);
        g << "set terminal pngcairo size " << spec.width << "," << spec.height << " font 'sans,10'\n";
        g << "set output " << quote(png) << "\n";
        g << "set title " << quote(spec.title) << " noenhanced\n";
        g << "set xlabel " << quote(spec.xlabel) << " noenhanced\n";
        g << "set ylabel " << quote(spec.ylabel) << " noenhanced\n";
        g << "set grid\nset key top right noenhanced\n";
        if (std::isfinite(spec.vline))
            g << "set arrow from " << spec.vline << ", graph 0 to " << spec.vline
              << ", graph 1 nohead dashtype 2 lc rgb 'gray40'\n";
        g << "plot ";
        for (size_t i = 0; i < spec.series.size(); ++i) {
            if (i) g << ", ";
            g << quote(data) << " index " << i << " using 1:2 with " << spec.series[i].style << " title "
              << quote(spec.series[i].label);
        }
        g << "\n";
        if (!g) throw PlotError(path + ": cannot write plot script");
    }
    pid_t pid;
    std::string prog = "gnuplot";
    char *argv[] = {prog.data(), const_cast<char *>(script.c_str()), nullptr};
    if (posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ) != 0)
        throw PlotError("plot: cannot run gnuplot (install gnuplot-nox; scripts/setup.sh does)");
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw PlotError("plot: gnuplot failed for " + path);
    if (std::rename(png.c_str(), path.c_str()) != 0) throw PlotError(path + ": cannot write PNG");
}

}  // namespace slosh
