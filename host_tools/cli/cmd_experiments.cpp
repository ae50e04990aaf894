// cmd_experiments.cpp - `slosh experiments`: the tilt-compensation paper's
// three experiments, uncompensated and compensated.
#include <cstdio>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "tilt_experiments.hpp"

namespace slosh {

const char *const kExperimentsHelp =
    "usage: slosh experiments [--radius R] [--height H] [--markdown FILE]\n"
    "\n"
    "Reproduces in simulation the three experiments of the slosh-free tilt paper\n"
    "(straight 0.5 m line with a 180 deg turn; planar pick-and-place path with a 90 deg\n"
    "turn; its 3D extension with +0.25 m in z), each for the four durations of Tables II-IV,\n"
    "with limits calibrated to the tables' durations and peak accelerations. Every\n"
    "commanded motion goes through the 6-DOF PMD (N = 3) and PEN-tan estimators without\n"
    "compensation (NC), compensated about the first-mode pendulum mass (C-pen) and\n"
    "compensated about the base centre (C-base). Default container: R = 49 mm, h = 78 mm.\n";

int cmd_experiments(const std::vector<std::string> &argv)
{
    CommandLine cl(kExperimentsHelp);
    const ContainerOptions container(cl);
    std::string markdown;
    cl.text("markdown", markdown, "FILE");
    cl.parse(argv);
    const slosh_params p = container.params(3);
    OutputTransaction txn;
    std::ostream *table = markdown.empty() ? nullptr : &txn.stream("--markdown", markdown);
    std::string md;
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "| path | T_e [s] table / sim | acc [m/s^2] table / sim | rot acc [rad/s^2] table / sim | PMD NC [mm] | PMD C-pen "
                  "[mm] (%%) | PMD C-base [mm] (%%) | PMD residual NC / C-pen [mm] | PEN NC [mm] | PEN C-pen [mm] (%%) | "
                  "PEN C-base [mm] (%%) | measured NC / C [mm] |\n"
                  "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    md += buf;
    double worst_pmd = 0, worst_pen = 0, worst_pmd_base = 0, worst_pen_base = 0;
    for (const TiltExperiment &e : tilt_paper_experiments()) {
        const TiltResult r = run_tilt_experiment(e, p.container);
        const double q1 = r.pmd_peak[1] / r.pmd_peak[0], q2 = r.pmd_peak[2] / r.pmd_peak[0];
        const double e1 = r.pen_peak[1] / r.pen_peak[0], e2 = r.pen_peak[2] / r.pen_peak[0];
        worst_pmd = std::max(worst_pmd, q1);
        worst_pen = std::max(worst_pen, e1);
        worst_pmd_base = std::max(worst_pmd_base, q2);
        worst_pen_base = std::max(worst_pen_base, e2);
        std::snprintf(buf, sizeof buf,
                      "| %s | %.2f / %.2f | %.1f / %.2f | %.1f / %.2f | %.2f | %.2f (%.1f) | %.2f (%.1f) | %.2f / %.2f | %.2f | "
                      "%.3f (%.2f) | %.2f (%.1f) | %.1f / %.1f |\n",
                      e.path.c_str(), e.duration, r.duration, e.table_acc, r.peak_acc, e.table_rot, r.peak_rot, r.pmd_peak[0] * 1e3,
                      r.pmd_peak[1] * 1e3, 100 * q1, r.pmd_peak[2] * 1e3, 100 * q2, r.pmd_residual[0] * 1e3,
                      r.pmd_residual[1] * 1e3, r.pen_peak[0] * 1e3, r.pen_peak[1] * 1e3, 100 * e1, r.pen_peak[2] * 1e3,
                      100 * e2, e.table_eta_nc, e.table_eta_c);
        md += buf;
        std::fputs(buf, stdout);
        std::fflush(stdout);
    }
    std::snprintf(buf, sizeof buf,
                  "\nworst compensated / uncompensated peak: about the pendulum mass PMD %.1f %%, PEN-tan %.2f %%; "
                  "about the base centre PMD %.1f %%, PEN-tan %.1f %%\n",
                  100 * worst_pmd, 100 * worst_pen, 100 * worst_pmd_base, 100 * worst_pen_base);
    md += buf;
    std::fputs(buf, stdout);
    if (table) {
        *table << md;
        txn.commit();
    }
    return 0;
}

}  // namespace slosh
