// cmd_online.cpp - `slosh online`: one move through the controller tick.
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <sstream>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commanded_motion.hpp"
#include "commands.hpp"
#include "limits.hpp"
#include "plot.hpp"
#include "text_escape.hpp"

namespace slosh {

const char *const kOnlineHelp =
    "usage: slosh online --to X,Y,Z [--from X,Y,Z] [--rotate DEG] [--vmax V --amax A --jmax J]\n"
    "                    [--wmax W --dwmax DW --ddwmax DDW] [--tilt on|off] [--pivot-at-pendulum]\n"
    "                    [--zero-stages K] [--order 3|4 --smax S] [--radius R --height H] [--rest S]\n"
    "                    [--realtime]\n"
    "                    --out traj.csv [--plot traj.png]\n"
    "\n"
    "Runs the 1 kHz controller tick on one move of the rotation centre from --from (default\n"
    "0,0,0) to --to [m] with a rotation of --rotate degrees about z, and writes the commanded\n"
    "container base-centre motion as a motion CSV (theta block without tilt, 6-DOF block\n"
    "with it) plus the predicted heights eta_pmd (PMD N=3) and eta_pen (PEN-tan) [m].\n"
    "  --vmax/--amax/--jmax     translation limits [m/s, m/s^2, m/s^3]\n"
    "  --wmax/--dwmax/--ddwmax  rotation limits [rad/s, rad/s^2, rad/s^3]\n"
    "  --tilt on|off            tilt compensation (default on)\n"
    "  --pivot-at-pendulum      rotation centre at the first-mode pendulum mass (h/2 + h_1\n"
    "                           above the base); default: at the base centre (tool point)\n"
    "  --zero-stages K          FIR stages of k 2 pi/omega_1 (0: none)\n"
    "  --order 3|4              translation stages from limits: v, a, j or also snap (--smax, m/s^4)\n"
    "  --rest S                 rest simulated after the move (default 1 s, at most 120 s)\n"
    "  --realtime               run against the wall clock (absolute-deadline sleeps);\n"
    "                           default: simulated clock, as fast as possible\n"
    "Defaults of the limits, stages and order are the controller's (slosh_ctrl_config_default),\n"
    "listed below.\n"
    "Prints peak heights, durations and the tick timing (compute time, deadline misses).\n"
    "Fails with nothing written when the tick rejects the setpoint (exit 2, with the\n"
    "controller's reason) or the move has not come to rest after 120 s (exit 1).\n";

namespace {

void parse_vec3(const std::string &name, const std::string &s, double out[3])
{
    const std::vector<double> v = parse_number_list(name, s, 3, "X,Y,Z");
    for (int i = 0; i < 3; ++i) out[i] = v[static_cast<size_t>(i)];
}

}  // namespace

static_assert(kOnlineMaxMoveSeconds == 120 && kOnlineMaxRestSeconds == 120, "the limits are quoted in kOnlineHelp");

int cmd_online(const std::vector<std::string> &argv)
{
    CommandLine cl(kOnlineHelp);
    const ContainerOptions container(cl);
    std::string to_text, from_text = "0,0,0", tilt = "on", out, plot;
    double rotate_deg = 0, rest = 1.0;
    // Defaults: the controller's own (slosh_ctrl_config_default), listed by --help.
    slosh_ctrl_config defaults;
    slosh_container water;
    slosh_container_water(&water, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
    slosh_ctrl_config_default(&defaults, &water);
    double vmax = defaults.lin.vel, amax = defaults.lin.acc, jmax = defaults.lin.jerk, smax = defaults.lin.snap;
    double wmax = defaults.rot.vel, dwmax = defaults.rot.acc, ddwmax = defaults.rot.jerk;
    int zero_stages = defaults.zero_mode_periods, order = defaults.lin_order;
    bool pivot_at_pendulum = false, realtime = false;
    cl.required("to", to_text, "X,Y,Z");
    cl.text("from", from_text, "X,Y,Z");
    cl.number("rotate", rotate_deg, "DEG", false);
    cl.number("vmax", vmax, "V", true);
    cl.number("amax", amax, "A", true);
    cl.number("jmax", jmax, "J", true);
    cl.number("smax", smax, "S", true);
    cl.number("wmax", wmax, "W", true);
    cl.number("dwmax", dwmax, "DW", true);
    cl.number("ddwmax", ddwmax, "DDW", true);
    cl.text("tilt", tilt, "on|off");
    cl.flag("pivot-at-pendulum", pivot_at_pendulum);
    cl.integer("zero-stages", zero_stages, 0, 8, "K");
    cl.integer("order", order, 3, 4, "3|4");
    cl.number("rest", rest, "S", false);
    cl.flag("realtime", realtime);
    cl.required("out", out, "FILE");
    cl.text("plot", plot, "FILE");
    cl.parse(argv);
    const slosh_params p = container.params(3);
    slosh_ctrl_config cfg;
    slosh_ctrl_config_default(&cfg, &p.container);
    cfg.centre_at_pendulum = pivot_at_pendulum ? 1 : 0;
    cfg.zero_mode_periods = zero_stages;
    cfg.lin_order = order;
    double from[3], to[3];
    parse_vec3("from", from_text, from);
    parse_vec3("to", to_text, to);
    for (int i = 0; i < 3; ++i) cfg.initial_position[i] = from[i];
    if (tilt != "on" && tilt != "off") throw UsageError("--tilt: expected on or off, got '" + printable(tilt) + "'");
    slosh_setpoint sp;
    for (int i = 0; i < 3; ++i) sp.target[i] = to[i];
    sp.gamma = rotate_deg * 3.14159265358979323846 / 180.0;
    sp.lin = {vmax, amax, jmax, smax};
    sp.rot = {wmax, dwmax, ddwmax, 0};
    sp.tilt = tilt == "on";
    cfg.lin = sp.lin;
    cfg.rot = sp.rot;
    if (rest < 0) throw UsageError("--rest: must be >= 0");
    if (rest > kOnlineMaxRestSeconds) {
        std::ostringstream os;
        os << "--rest: at most " << kOnlineMaxRestSeconds << " s, got " << rest;
        throw UsageError(os.str());
    }
    auto probe = std::make_unique<slosh_ctrl>();  // large: the FIR buffers live inside
    slosh_status st = slosh_ctrl_init(probe.get(), &cfg);
    if (st != SLOSH_OK)
        throw UsageError(std::string("controller configuration (limits, start point, tilt bound): ") +
                         slosh_status_str(st));
    st = slosh_ctrl_check_setpoint(probe.get(), &sp);
    if (st != SLOSH_OK) {
        std::ostringstream os;
        os << "setpoint rejected: " << slosh_status_str(st) << " (workspace box " << cfg.workspace_min[0] << ".."
           << cfg.workspace_max[0] << " m per axis, |rotation| <= " << cfg.gamma_max * 180 / 3.14159265358979 << " deg, "
           << "--amax must keep the tilt within " << cfg.tilt_max << " rad)";
        throw UsageError(os.str());
    }
    OutputTransaction txn;  // both outputs or neither
    std::ostream &csv = txn.stream("--out", out);
    const std::string png = plot.empty() ? "" : txn.file("--plot", plot);
    const ClockMode mode = realtime ? ClockMode::WallClock : ClockMode::Simulated;
    const CommandedRun run = run_scenario(cfg, {{0, sp}}, rest, mode, kOnlineMaxMoveSeconds + rest);
    // A run that did not do what was asked fails, with nothing written.
    if (run.rejected)
        throw UsageError(std::string("setpoint rejected by the controller tick: ") + slosh_status_str(run.reject_status));
    if (!run.finished) {
        const slosh_ctrl_output &o = run.samples.back().out;
        double d2 = 0;
        for (int i = 0; i < 3; ++i) d2 += (o.centre[i] - to[i]) * (o.centre[i] - to[i]);
        std::ostringstream os;
        os << "time limit reached: the move has not come to rest after " << kOnlineMaxMoveSeconds
           << " s; distance to the target " << std::sqrt(d2) << " m, rotation left "
           << std::fabs(sp.gamma - o.gamma) * 180 / 3.14159265358979 << " deg (raise --vmax/--amax/--jmax or "
           << "--wmax/--dwmax/--ddwmax)";
        throw std::runtime_error(os.str());
    }

    write_commanded_csv(csv, run);
    if (!png.empty()) {
        PlotSpec plot;
        plot.title = "slosh online: tilt " + tilt + (cfg.centre_at_pendulum ? ", centre at pendulum mass" : ", centre at base");
        plot.xlabel = "t [s]";
        plot.ylabel = "predicted sloshing height [mm]";
        plot.vline = run.motion_end;
        PlotSeries pmd{"PMD N=3", {}, {}, "lines lw 2"}, pen{"PEN-tan", {}, {}, "lines lw 2"};
        for (const auto &s : run.samples) {
            pmd.x.push_back(s.t);
            pmd.y.push_back(s.out.eta_pmd * 1e3);
            pen.x.push_back(s.t);
            pen.y.push_back(s.out.eta_pen * 1e3);
        }
        plot.series = {pmd, pen};
        plot_png(png, plot);
    }
    txn.commit();

    double peak_pmd = 0, peak_pen = 0, res_pmd = 0, res_pen = 0, acc = 0, tilt_max = 0;
    for (const auto &s : run.samples) {
        const slosh_ctrl_output &o = s.out;
        const bool during = s.t <= run.motion_end;
        (during ? peak_pmd : res_pmd) = std::max(during ? peak_pmd : res_pmd, o.eta_pmd);
        (during ? peak_pen : res_pen) = std::max(during ? peak_pen : res_pen, o.eta_pen);
        acc = std::max(acc, std::sqrt(o.centre_acc[0] * o.centre_acc[0] + o.centre_acc[1] * o.centre_acc[1] +
                                      o.centre_acc[2] * o.centre_acc[2]));
        tilt_max = std::max(tilt_max, o.tilt);
    }
    std::printf("move: %.3f s, peak |acc| of the rotation centre %.3f m/s^2, max tilt %.2f deg\n", run.motion_end, acc,
                tilt_max * 180 / 3.14159265358979);
    std::printf("predicted peak during the move: PMD N=3 %.2f mm, PEN-tan %.2f mm\n", peak_pmd * 1e3, peak_pen * 1e3);
    std::printf("predicted max after the move:   PMD N=3 %.2f mm, PEN-tan %.2f mm\n", res_pmd * 1e3, res_pen * 1e3);
    std::printf("%s\n", format_stats(run.stats, mode, 1.0 / cfg.dt).c_str());
    std::printf("wrote %s%s%s\n", printable(out).c_str(), plot.empty() ? "" : " and ", printable(plot).c_str());
    return 0;
}

}  // namespace slosh
