// plot.cpp - gnuplot driver (see header).
#include "plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "signal_cleanup.hpp"
#include "temp_dir.hpp"

namespace slosh {
namespace {

// Text as a gnuplot string expression: single-quoted pieces (nothing is
// expanded inside them, no backquotes, no macros) joined by "'" where the
// text has a quote (the '' escape fails at the start of a string); a control
// character (a newline would end the command) becomes '?'.
std::string quote(const std::string &s)
{
    std::string out = "('";
    for (char c : s) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (c == '\'') out += "'.\"'\".'";
        else if (u < 0x20 || u == 0x7f) out += '?';
        else out += c;
    }
    return out + "')";
}

}  // namespace

void plot_png(const std::string &path, const PlotSpec &spec)
{
    if (spec.series.empty()) throw PlotError("plot: no data series");
    TempDir tmp("slosh_plot_");
    const std::string data = tmp.file("data.dat"), script = tmp.file("plot.gp"), png = tmp.file("plot.png");
    {
        std::ofstream d(data);
        d.precision(9);
        for (const auto &s : spec.series) {
            for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
                if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) d << s.x[i] << ' ' << s.y[i] << '\n';
            d << "\n\n";  // gnuplot data-set separator
        }
        if (!d) throw PlotError("plot: cannot write plot data");
    }
    {
        std::ofstream g(script);
        g << "set terminal pngcairo size " << spec.width << "," << spec.height << " font 'sans,10'\n";
        g << "set output 'plot.png'\n";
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
            g << "'data.dat' index " << i << " using 1:2 with " << spec.series[i].style << " title "
              << quote(spec.series[i].label);
        }
        g << "\n";
        if (!g) throw PlotError("plot: cannot write plot script");
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addchdir_np(&fa, tmp.path().c_str());
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid;
    std::string prog = "gnuplot", arg = "plot.gp";
    char *argv[] = {prog.data(), arg.data(), nullptr};
    int handle;
    const int sp = spawn_tracked(&pid, &handle, "gnuplot", &fa, argv);
    posix_spawn_file_actions_destroy(&fa);
    if (sp != 0) throw PlotError("plot: cannot run gnuplot (install gnuplot-nox; scripts/setup.sh does)");
    int status = 0;
    pid_t w;
    while ((w = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    cleanup_forget(handle);
    if (w < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) throw PlotError("plot: gnuplot failed");
    std::ifstream in(png, std::ios::binary);
    if (!in.is_open()) throw PlotError("plot: gnuplot wrote no image");
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << in.rdbuf();
    out.flush();
    if (!out) throw PlotError("plot: cannot write the PNG");
}

}  // namespace slosh
