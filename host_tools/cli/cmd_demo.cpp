// cmd_demo.cpp - `slosh demo`: the six paper motions through PMD (N = 3) and
// PEN-tan, one CSV and one PNG per motion, and a summary table.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "paper_paths.hpp"
#include "plot.hpp"
#include "estimate_run.hpp"

namespace slosh {

const char *const kDemoHelp =
    "usage: slosh demo [--out-dir DIR] [--radius R] [--height H]\n"
    "\n"
    "Estimates the sloshing height on the paper's six Table 3 motions (Se, Sc, Sg, Te, Tc,\n"
    "Tg, Table 4 durations, 0.5 T of rest) with the PMD model (N = 3) and the pendulum\n"
    "with the PEN-tan height, and writes to DIR (default out/demo):\n"
    "  <path>.csv    t,eta_pmd,eta_pen_tan [m]\n"
    "  <path>.png    both traces against time\n"
    "  summary.md    peak during the motion, max and mean at rest, per model\n";

int cmd_demo(const std::vector<std::string> &argv)
{
    CommandLine cl(kDemoHelp);
    const ContainerOptions container(cl);
    std::string dir = "out/demo";
    cl.text("out-dir", dir, "DIR");
    cl.parse(argv);
    OutputTransaction txn;  // every file of the demo, written together at the end
    txn.folder("--out-dir", dir);
    const slosh_params p3 = container.params(3), p1 = container.params(1);
    EstimateSettings pmd, pen;
    pmd.config = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0.0, 1};
    pen.config = {SLOSH_MODEL_PEN, SLOSH_HEIGHT_PEN_TAN, 0.0, 1};

    std::ostringstream md;
    char buf[256];
    std::snprintf(buf, sizeof buf, "Container: R = %.1f mm, h = %.1f mm (h/R = %.2f), water. RK4 at 1 kHz.\n\n",
                  p3.container.radius * 1e3, p3.container.fill_height * 1e3,
                  p3.container.fill_height / p3.container.radius);
    md << buf;
    md << "| motion | kind | T [s] | PMD N=3 peak [mm] | PMD rest max [mm] | PMD rest mean [mm] | PEN-tan peak [mm] "
          "| PEN-tan rest max [mm] | PEN-tan rest mean [mm] |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
    bool any_beyond = false;
    for (PaperPath path : all_paper_paths()) {
        const double T = paper_path_duration(path);
        const Motion m = PaperPathMotion(path, T).sample(1000.0, T);
        pmd.rest = pen.rest = 0.5 * T;
        const HeightTrace a_tr = estimate_motion(m, p3, pmd), b_tr = estimate_motion(m, p1, pen);
        const std::string name = paper_path_name(path);
        const std::string base = (std::filesystem::path(dir) / name).string();
        std::ostream &csv = txn.stream("--out-dir", base + ".csv");
        csv << "t,eta_pmd,eta_pen_tan\n";
        for (size_t i = 0; i < a_tr.t.size(); ++i) {
            std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g\n", a_tr.t[i], a_tr.eta[i], b_tr.eta[i]);
            csv << buf;
        }
        PlotSpec plot;
        plot.title = "Path " + name + " (Table 3), T = " + std::to_string(T).substr(0, 3) + " s";
        plot.xlabel = "t [s]";
        plot.ylabel = "sloshing height [mm]";
        plot.vline = T;
        PlotSeries s1{"PMD N=3", a_tr.t, {}, "lines lw 2"}, s2{"PEN-tan", b_tr.t, {}, "lines lw 2"};
        for (double e : a_tr.eta) s1.y.push_back(e * 1e3);
        for (double e : b_tr.eta) s2.y.push_back(e * 1e3);
        plot.series = {s1, s2};
        plot_png(txn.file("--out-dir", base + ".png"), plot);
        const TraceSummary sa = summarize(a_tr), sb = summarize(b_tr);
        std::snprintf(buf, sizeof buf, "| %s | %s | %.1f | %.2f%s | %.2f | %.2f | %.2f%s | %.2f | %.2f |\n",
                      name.c_str(), rotation_kind_name(m.kind), T, sa.max_motion * 1e3, sa.beyond ? " †" : "",
                      sa.max_rest * 1e3, sa.mean_rest * 1e3, sb.max_motion * 1e3, sb.beyond ? " †" : "",
                      sb.max_rest * 1e3, sb.mean_rest * 1e3);
        md << buf;
        any_beyond = any_beyond || sa.beyond || sb.beyond;
    }
    if (any_beyond)
        md << "\n† the height exceeds the fill height h during the run: no model here holds there, so the "
              "figure is not physical (the estimate CSV's out_of_range column).\n";
    const std::string summary = (std::filesystem::path(dir) / "summary.md").string();
    txn.stream("--out-dir", summary) << md.str();
    txn.commit();
    std::fputs(md.str().c_str(), stdout);
    std::printf("\nwrote %s, <path>.csv and <path>.png for Se Sc Sg Te Tc Tg in %s\n", summary.c_str(), dir.c_str());
    return 0;
}

}  // namespace slosh
