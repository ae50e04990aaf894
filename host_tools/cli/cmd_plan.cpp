// cmd_plan.cpp - `slosh plan`: the offline time-optimal motion law on an assigned path.
#include <cmath>
#include <cstdio>
#include <string>

#include "atomic_file.hpp"
#include "cli_args.hpp"
#include "commands.hpp"
#include "file_names.hpp"
#include "planner.hpp"
#include "planner_output.hpp"
#include "planner_verify.hpp"
#include "planner_thesis_paths.hpp"
#include "planner_volumes.hpp"
#include "robot_constraint.hpp"
#include "text_escape.hpp"

namespace slosh {

const char *const kPlanHelp =
    "usage: slosh plan --path line|arch|bspline|thesis-path2|way-volumes\n"
    "                  [--length L --direction x|y|z|X,Y,Z]\n"
    "                  [--arch-radius r --arch-gamma DEG] [--bspline FILE.json] [--way-volumes FILE]\n"
    "                  [--radius R --height H] --eta-max ETA [--model lp|pmd] [--jerk-weight K]\n"
    "                  [--jerk-max U] [--containers N --spacing IC --constrain all|ec|ic-ec\n"
    "                  --theta0-deg A --theta-end-deg B --tray-offset DX,DY\n"
    "                  --theta-law linear|free --theta-points M]\n"
    "                  [--robot smart-six --robot-origin X,Y,Z] --out-dir DIR [--plot]\n"
    "\n"
    "Plans the time-optimal rest-to-rest law s(t) along an assigned path of the tray origin O'\n"
    "(minimum t_end + K int jerk^2 dt, |jerk| <= U) that keeps the sloshing height of the chosen\n"
    "containers below ETA during the motion and below 0.2 ETA after it (thesis eq. 3.13).\n"
    "  --path line     straight line of --length L [m] from the origin along --direction\n"
    "  --path arch     semicircle of radius r (diameter 2r on x from the origin), its plane turned\n"
    "                  by --arch-gamma degrees about x (90: vertical)\n"
    "  --path bspline  {\"degree\": 3..7, \"control_points\": [[x,y,z],...], \"knots\": [...] optional}\n"
    "  --path thesis-path2  the thesis' Path 2 (Trajectory 2 with --theta-end-deg 180), reconstructed:\n"
    "                  up 0.3 m, seven 0.2 m legs at right angles at z = 0.3 m, down 0.3 m (README)\n"
    "  --path way-volumes  the path is free: from start to end through the spheres (radius rho, optional\n"
    "                  z bounds; rho 0: a waypoint) of --way-volumes FILE, JSON {\"start\": [x,y,z],\n"
    "                  \"end\": [x,y,z], \"volumes\": [{\"centre\": [x,y,z], \"radius\": rho, \"z_min\": z,\n"
    "                  \"z_max\": z, \"s\": s}], \"z_min\", \"z_max\", \"path_points\"} or CSV with the header\n"
    "                  kind,x,y,z,radius,z_min,z_max,s (kinds start, end, volume, point, bounds);\n"
    "                  the law and the path's control points are solved together (SLSQP, exact\n"
    "                  gradients); also writes DIR/path.json (the path found, a --bspline file);\n"
    "                  an Lp joint law the nonlinear verifier refuses is moved on with its path by a\n"
    "                  joint stage of the PMD model, and that path planned with it; an Lp law the\n"
    "                  verifier refuses already on the starting path sends the whole search to the\n"
    "                  PMD model (both said on stderr; plan.json way_volumes.pmd_stage, pmd_from_start,\n"
    "                  solver.lp_t_end: the refused Lp law's duration, lp_tightenings 0)\n"
    "  --model         lp: linearised mode 1 + forced-vortex term (thesis L_p, default);\n"
    "                  pmd: the nonlinear paraboloidal mass-damper, --pmd-modes N (default 3)\n"
    "  --containers N  in a row on the tray's x' axis at --spacing [m], centred on O' (+ --tray-offset);\n"
    "                  the tray turns about z from --theta0-deg to --theta-end-deg, linearly in s\n"
    "                  (--theta-law linear, default) or along a free law (--theta-law free): theta(s)\n"
    "                  a cubic B-spline of --theta-points M control points (4..12, default 6), the\n"
    "                  ends at the given angles, the M - 2 others unknowns solved with the law (exact\n"
    "                  gradients); planned from the verified linear plan and kept only if it verifies\n"
    "                  no slower (plan.json: theta_law, with the linear plan's t_end); not with\n"
    "                  --robot or --path way-volumes\n"
    "                  --constrain ic-ec (default: containers 1 and N), ec (N only) or all\n"
    "  --algorithm     slsqp (default), auglag-lbfgs or mma; --single-start: the quintic start only;\n"
    "  --verbose       every solver start and every tightening round on stderr as it ends\n"
    "  --law-points N  control points of the law's degree-5 B-spline (8..50, default 20)\n"
    "  --robot smart-six  the Comau Smart-Six carries the tray (flange down, tool frame = tray frame)\n"
    "                  with the path's origin at --robot-origin in its base frame (default 0.8,0,0.3):\n"
    "                  path points out of reach, singular or beyond a joint position limit are\n"
    "                  refused (exit 2, their s listed); joint speeds are kept within the limits\n"
    "Every plan is re-simulated for every container by the nonlinear PMD (N = 3, RK4 at 1 kHz); if\n"
    "a verified peak exceeds ETA (or the residual 0.2 ETA), the planning limit is tightened by the\n"
    "ratio found and the law solved again from the last law (plan.json reports how often and by\n"
    "how much); an Lp law whose residual stays above 0.2 ETA models modes 2 and 3 in its residual\n"
    "bound, then plans a lower peak (the nonlinear mode 1 keeps oscillating at large amplitudes);\n"
    "an Lp plan still refused after 6 tightenings is planned with the PMD model from its last law\n"
    "(said on stderr; plan.json solver.lp_unverified).\n"
    "Writes DIR/plan.json, DIR/law.csv (t,s,ds,dds,ddds and the tray pose at 1 kHz),\n"
    "DIR/container_<i>.csv (motion CSVs for slosh estimate --motion) and with --plot DIR/heights.png.\n"
    "slosh law --plan DIR --c-source FILE.c turns a one-container plan into C source for the MCU images.\n"
    "Limits no law meets within 60 s, a degenerate spline or bad numbers: exit code 2, no files.\n";

namespace {

planner::Vec3 parse_direction(const std::string &s)
{
    if (s == "x") return {1, 0, 0};
    if (s == "y") return {0, 1, 0};
    if (s == "z") return {0, 0, 1};
    if (s == "-x") return {-1, 0, 0};
    if (s == "-y") return {0, -1, 0};
    if (s == "-z") return {0, 0, -1};
    const std::vector<double> v = parse_number_list("direction", s, 3, "X,Y,Z");
    return {v[0], v[1], v[2]};
}

}  // namespace

int cmd_plan(const std::vector<std::string> &argv)
{
    using namespace planner;
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    CommandLine cl(kPlanHelp);
    const ContainerOptions container(cl);
    std::string path_kind, direction = "x", bspline, model = "lp", constrain = "ic-ec", out_dir,
                algorithm = "slsqp", offset = "0,0", robot, robot_origin = "0.8,0,0.3";
    double length = 0.5, arch_radius = 0.4, arch_gamma = 90, eta_max = 0, jerk_weight = 1e-3, jerk_max = 0,
           spacing = 0.15, theta0 = 0, theta_end = 0;
    int containers = 1, pmd_modes = 3, law_points = 20, theta_points = 6;
    std::string theta_law = "linear";
    bool plot = false, single = false;
    cl.required("path", path_kind, "line|arch|bspline|thesis-path2|way-volumes");
    const CLI::Option *o_len = cl.number("length", length, "L", true);
    const CLI::Option *o_dir = cl.text("direction", direction, "x|y|z|X,Y,Z");
    const CLI::Option *o_ar = cl.number("arch-radius", arch_radius, "r", true);
    const CLI::Option *o_ag = cl.number("arch-gamma", arch_gamma, "DEG", false);
    const CLI::Option *o_bs = cl.text("bspline", bspline, "FILE");
    std::string way_file;
    const CLI::Option *o_wv = cl.text("way-volumes", way_file, "FILE");
    const CLI::Option *o_eta = cl.number("eta-max", eta_max, "ETA", true, "required");
    cl.text("model", model, "lp|pmd");
    const CLI::Option *o_modes = cl.integer("pmd-modes", pmd_modes, 1, 5, "N");
    cl.number("jerk-weight", jerk_weight, "K", false);
    const CLI::Option *o_jmax = cl.number("jerk-max", jerk_max, "U", true, "none");
    cl.integer("containers", containers, 1, 16, "N");
    cl.number("spacing", spacing, "IC", true);
    cl.text("constrain", constrain, "all|ec|ic-ec");
    cl.number("theta0-deg", theta0, "A", false);
    const CLI::Option *o_te = cl.number("theta-end-deg", theta_end, "B", false, "theta0");
    cl.text("tray-offset", offset, "DX,DY");
    cl.text("theta-law", theta_law, "linear|free");
    const CLI::Option *o_tp = cl.integer("theta-points", theta_points, 4, 12, "M");
    cl.text("algorithm", algorithm, "NAME");
    cl.integer("law-points", law_points, 8, 50, "N");
    cl.flag("single-start", single);
    bool verbose = false;
    cl.flag("verbose", verbose);
    cl.required("out-dir", out_dir, "DIR");
    cl.flag("plot", plot);
    const CLI::Option *o_robot = cl.text("robot", robot, "smart-six", "none");
    const CLI::Option *o_rorg = cl.text("robot-origin", robot_origin, "X,Y,Z");
    cl.parse(argv);
    if (!given(o_eta)) throw UsageError("--eta-max is required");

    PlanSpec spec;
    spec.container = container.params(3).container;
    if (!(eta_max < spec.container.fill_height))
        throw UsageError("--eta-max must be below the fill height --height (no model stands for more)");
    spec.eta_max = eta_max;
    if (model == "lp") spec.model = PlanModel::Lp;
    else if (model == "pmd") spec.model = PlanModel::Pmd;
    else throw UsageError("--model: lp or pmd, got '" + printable(model) + "'");
    if (given(o_modes) && spec.model != PlanModel::Pmd) throw UsageError("--pmd-modes goes with --model pmd");
    spec.pmd_modes = pmd_modes;
    if (jerk_weight < 0) throw UsageError("--jerk-weight must be >= 0");
    spec.jerk_weight = jerk_weight;
    if (given(o_jmax)) spec.jerk_max = jerk_max;
    spec.tray.n_containers = containers;
    spec.tray.spacing = spacing;
    spec.tray.theta0 = theta0 * kDeg;
    spec.tray.theta_end = (given(o_te) ? theta_end : theta0) * kDeg;
    const std::vector<double> off = parse_number_list("tray-offset", offset, 2, "DX,DY");
    spec.tray.offset_x = off[0];
    spec.tray.offset_y = off[1];
    if (constrain == "all") spec.constrain = Constrain::All;
    else if (constrain == "ec") spec.constrain = Constrain::Ec;
    else if (constrain == "ic-ec") spec.constrain = Constrain::IcEc;
    else throw UsageError("--constrain: all, ec or ic-ec, got '" + printable(constrain) + "'");
    spec.law_points = law_points;
    if (theta_law == "free") spec.tray.theta_law = ThetaLaw::Free;
    else if (theta_law != "linear") throw UsageError("--theta-law: linear or free, got '" + printable(theta_law) + "'");
    if (given(o_tp) && spec.tray.theta_law != ThetaLaw::Free) throw UsageError("--theta-points goes with --theta-law free");
    spec.tray.theta_points = theta_points;
    SolveOptions opt;
    if (algorithm == "auglag-lbfgs") opt.algorithm = Algorithm::AuglagLbfgs;
    else if (algorithm == "slsqp") opt.algorithm = Algorithm::Slsqp;
    else if (algorithm == "mma") opt.algorithm = Algorithm::Mma;
    else throw UsageError("--algorithm: auglag-lbfgs, slsqp or mma, got '" + printable(algorithm) + "'");
    opt.multi_start = !single;
    opt.verbose = verbose;

    const bool line = path_kind == "line", arch = path_kind == "arch", spline = path_kind == "bspline",
               volumes = path_kind == "way-volumes", path2 = path_kind == "thesis-path2";
    if (!line && !arch && !spline && !volumes && !path2)
        throw UsageError("--path: line, arch, bspline, thesis-path2 or way-volumes, got '" + printable(path_kind) + "'");
    if (given(o_wv) != volumes) throw UsageError("--path way-volumes needs --way-volumes FILE (and only it)");
    if (volumes && given(o_robot)) throw UsageError("--robot does not go with --path way-volumes (the path is free)");
    if (spec.tray.theta_law == ThetaLaw::Free && (volumes || given(o_robot)))
        throw UsageError("--theta-law free does not go with --path way-volumes or --robot (not implemented)");
    if ((given(o_len) || given(o_dir)) && !line) throw UsageError("--length and --direction go with --path line");
    if ((given(o_ar) || given(o_ag)) && !arch) throw UsageError("--arch-radius and --arch-gamma go with --path arch");
    if (given(o_bs) != spline) throw UsageError("--path bspline needs --bspline FILE (and only it)");

    OutputTransaction txn;
    if (spline) {
        check_file_name("--bspline", bspline);
        txn.input(bspline);
    }
    WayProblem way;
    if (volumes) {
        check_file_name("--way-volumes", way_file);
        txn.input(way_file);
        way = read_way_volumes(way_file);
        check_way_problem(way);  // infeasible geometry: exit 2 before any solve
    }
    try {
        if (line) spec.path = Path::line(length, parse_direction(direction));
        else if (arch) spec.path = Path::arch(arch_radius, arch_gamma * kDeg);
        else if (spline) spec.path = read_spline_file(bspline);
        else if (path2) spec.path = thesis_path2();
    } catch (const PathError &e) {
        throw UsageError(std::string("--path ") + path_kind + ": " + e.what());
    }

    Vec3 origin{};
    RobotPathCheck arm;
    if (given(o_robot)) {
        if (robot != "smart-six") throw UsageError("--robot: smart-six, got '" + printable(robot) + "'");
        const std::vector<double> o = parse_number_list("robot-origin", robot_origin, 3, "X,Y,Z");
        origin = {o[0], o[1], o[2]};
        arm = smart_six_path(spec, origin);
        if (!arm.ok()) {
            std::string list;
            for (size_t i = 0; i < arm.bad_s.size() && i < 8; ++i) {
                char b[64];
                std::snprintf(b, sizeof b, "%s%.4f (%s)", i ? ", " : "", arm.bad_s[i], arm.bad_what[i].c_str());
                list += b;
            }
            throw UsageError("--robot smart-six: " + std::to_string(arm.bad_s.size()) +
                             " path points the arm cannot take, at s = " + list +
                             (arm.bad_s.size() > 8 ? ", ..." : ""));
        }
        spec.sdot_limit_s = arm.s;
        spec.sdot_limit = arm.sdot_max;
    } else if (given(o_rorg)) {
        throw UsageError("--robot-origin goes with --robot");
    }
    WayResult wr;
    if (volumes) {
        wr = plan_way_volumes(spec, way, opt);
        spec.path = wr.path;
    }
    const PlanResult r = volumes ? wr.plan : plan(spec, opt);
    if (r.verified && r.model != spec.model) {
        if (volumes && wr.pmd_stage && !wr.kept_start) {
            // The refused Lp law: the starting path's (the search ran in the PMD model from
            // the start) or the joint one (a PMD stage moved it on).
            const bool from_start = wr.pmd_from_start;
            std::fprintf(stderr,
                         "note: the %s %s (t_end %.4f s) did not verify under the nonlinear model (peak %.1f %%, "
                         "residual %.1f %% of the limits); %s %s model%s\n",
                         plan_model_name(spec.model), from_start ? "law on the starting path" : "joint path and law",
                         wr.lp_t_end, 100 * wr.lp_peak_ratio, 100 * wr.lp_residual_ratio,
                         from_start ? "the path and law were searched and planned with the" : "moved on by a joint stage of the",
                         plan_model_name(r.model), from_start ? "" : " and planned with it");
        } else if (r.lp_t_end > 0)
            std::fprintf(stderr,
                         "note: the %s plan did not verify under the nonlinear model (t_end %.4f s after %d "
                         "tightening(s)); planned with the %s model instead\n",
                         plan_model_name(spec.model), r.lp_t_end, r.lp_tightenings, plan_model_name(r.model));
        else
            std::fprintf(stderr, "note: the %s plan was refused (its residual cannot be verified); planned with the %s "
                                 "model instead\n",
                         plan_model_name(spec.model), plan_model_name(r.model));
        spec.model = r.model;  // the files describe the plan returned
    }
    if (!r.verified) {
        double worst = 0;
        for (const auto &c : r.containers) worst = std::fmax(worst, c.verified_peak);
        throw std::runtime_error("the plan still exceeds the limits after " + std::to_string(r.tightenings) +
                                 " tightenings (verified peak " + std::to_string(worst * 1e3) + " mm); nothing written");
    }
    const PlanProblem p(spec, r.eta_plan, r.residual_plan, r.steps);
    const double rate = opt.verify_rate;

    txn.folder("--out-dir", out_dir);
    const std::string dir = out_dir + "/";
    Json report = plan_json(spec, opt, r);
    RobotSpeedCheck speeds;
    if (given(o_robot)) {
        speeds = smart_six_speeds(p, r.x.data(), origin, rate);
        Json jr;
        jr["robot"] = "smart-six";
        jr["origin"] = {origin[0], origin[1], origin[2]};
        jr["min_position_margin_rad"] = json_number(arm.min_position_margin, "min_position_margin_rad");
        jr["worst_speed_ratio"] = json_number(speeds.worst_ratio, "worst_speed_ratio");
        jr["worst_speed_joint"] = speeds.worst_joint + 1;
        report["robot"] = jr;
    }
    if (volumes) {
        Json jw, ctrl = Json::array(), vols = Json::array();
        for (const Vec3 &c : wr.control)
            ctrl.push_back({json_number(c[0], "control_points"), json_number(c[1], "control_points"),
                            json_number(c[2], "control_points")});
        for (size_t j = 0; j < way.volumes.size(); ++j)
            vols.push_back({{"s", json_number(wr.s[j], "s")},
                            {"radius", json_number(way.volumes[j].radius, "radius")},
                            {"distance", json_number(wr.distance[j], "distance")}});
        jw["file"] = printable(way_file);
        jw["volumes"] = vols;
        jw["starting_path_cost"] = json_number(wr.initial_cost, "starting_path_cost");
        jw["found_path_cost"] = json_number(wr.final_cost, "found_path_cost");
        jw["kept_starting_path"] = wr.kept_start;
        jw["path_search"] = wr.joint ? "joint" : "nested";
        jw["path_search_evaluations"] = wr.outer_evaluations;
        jw["joint_restarts"] = wr.joint_restarts;
        jw["path_search_seconds"] = json_number(wr.outer_seconds, "path_search_seconds", 4);
        if (wr.lp_peak_ratio > 0) {  // the refused Lp law re-simulated by the verifier
            const std::string law = wr.pmd_from_start ? "lp_start" : "lp_joint";  // the starting path's, or the joint one
            jw[law + "_peak_ratio"] = json_number(wr.lp_peak_ratio, "lp_peak_ratio", 4);
            jw[law + "_residual_ratio"] = json_number(wr.lp_residual_ratio, "lp_residual_ratio", 4);
            jw["pmd_stage"] = wr.pmd_stage;
            jw["pmd_from_start"] = wr.pmd_from_start;
        }
        report["way_volumes"] = jw;
        Json path;
        path["degree"] = 3;
        path["control_points"] = ctrl;
        txn.stream("path.json", dir + "path.json") << json_text(path);
    }
    txn.stream("plan.json", dir + "plan.json") << json_text(report);
    write_law_csv(txn.stream("law.csv", dir + "law.csv"), p, r.x.data(), rate);
    for (int i = 0; i < containers; ++i) {
        const std::string name = "container_" + std::to_string(i + 1) + ".csv";
        write_motion_csv(txn.stream(name, dir + name), container_motion(p, r.x.data(), i, rate));
    }
    if (plot) plot_heights(txn.file("heights.png", dir + "heights.png"), p, r.x.data(), rate);
    txn.commit();

    std::printf("path: %s; %d container(s), model %s, eta_lim %.2f mm, k = %g\n", spec.path.describe().c_str(),
                containers, plan_model_name(spec.model), eta_max * 1e3, jerk_weight);
    if (volumes)
        std::printf("way-volumes: path search %d evaluations, %.2f s; law cost %.4f on the path found, %.4f on the "
                    "starting path%s\n",
                    wr.outer_evaluations, wr.outer_seconds, wr.final_cost, wr.initial_cost,
                    wr.kept_start ? " (kept: it verified faster)" : "");
    std::printf("t_end = %.4f s, cost = %.4f, solve %.3f s, %d evaluations, %s, grid %d steps\n", r.t_end, r.cost,
                r.solve_seconds, r.evaluations, algorithm_name(opt.algorithm), r.steps);
    if (spec.tray.theta_law == ThetaLaw::Free)
        std::printf("free theta law: %s; linear theta t_end = %.4f s (solve %.3f s of the total)\n",
                    r.theta_kept_linear ? "no faster verified law found, the linear one kept" : "kept", r.linear_t_end,
                    r.linear_seconds);
    if (r.tightenings > 0)
        std::printf("tightened %d time(s): planning limit %.2f mm (%.2f %% of eta_lim); first solve t_end = %.4f s, "
                    "verified peak %.2f mm\n",
                    r.tightenings, r.eta_plan * 1e3, 100.0 * r.eta_plan / eta_max, r.round_t_end[0],
                    r.round_peak[0] * 1e3);
    std::printf("%-9s %-5s %12s %12s %12s %12s\n", "container", "cons", "planned[mm]", "verified[mm]",
                "margin[mm]", "residual[mm]");
    for (size_t i = 0; i < r.containers.size(); ++i) {
        const ContainerReport &c = r.containers[i];
        std::printf("%-9zu %-5s %12.3f %12.3f %12.3f %12.3f\n", i + 1, c.constrained ? "yes" : "no",
                    c.planned_peak * 1e3, c.verified_peak * 1e3, (eta_max - c.verified_peak) * 1e3,
                    c.verified_residual * 1e3);
    }
    if (given(o_robot))
        std::printf("smart-six: joint %d at %.1f %% of its speed limit, position margin %.3f rad\n",
                    speeds.worst_joint + 1, 100.0 * speeds.worst_ratio, arm.min_position_margin);
    std::printf("wrote %s (plan.json, law.csv, container_1..%d.csv%s%s)\n", printable(out_dir).c_str(), containers,
                volumes ? ", path.json" : "", plot ? ", heights.png" : "");
    return 0;
}

}  // namespace slosh
