// line_scenario.cpp - the built-in MCU scenario and its fixed-point data (see header).
#include "line_scenario.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace slosh {

slosh_ctrl_config line_scenario_config()
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, SLOSH_PAPER_RADIUS, SLOSH_PAPER_FILL_HEIGHT);
    slosh_ctrl_config_default(&cfg, &water);
    return cfg;
}

slosh_setpoint line_scenario_setpoint()
{
    return {{0.5, 0, 0}, 3.14159265358979, {1.0, 3.0, 30.0, 0}, {6.0, 20.0, 300.0, 0}, 1};
}

slosh_ctrl_q31_config line_scenario_config_q31()
{
    const slosh_ctrl_config cfg = line_scenario_config();
    slosh_ctrl_q31_config q;
    const slosh_status st = slosh_qdesign_ctrl(&cfg, nullptr, nullptr, &q);
    if (st != SLOSH_OK) throw std::runtime_error(std::string("fixed-point design: ") + slosh_status_str(st));
    return q;
}

slosh_setpoint_q31 to_setpoint_q31(const slosh_setpoint &sp, const slosh_ctrl_q31_config &c)
{
    slosh_setpoint_q31 q;
    slosh_qdesign_setpoint(&sp, &c, &q);
    return q;
}

namespace {

class Writer {
public:
    std::ostringstream os;
    int depth = 1;
    void field(const char *name, long long v) { indent() << '.' << name << " = " << v << ",\n"; }
    // A real of the float images in the literal both float and double builds read
    // exactly as the double value, rounded once (SLOSH_R casts it to slosh_real).
    static std::string real(double v)
    {
        char buf[40];
        std::snprintf(buf, sizeof buf, "SLOSH_R(%.17g)", v);
        return buf;
    }
    void real_field(const char *name, double v) { indent() << '.' << name << " = " << real(v) << ",\n"; }
    void real_array(const char *name, const double *v, int n)
    {
        indent() << '.' << name << " = {";
        for (int i = 0; i < n; ++i) os << (i ? ", " : "") << real(v[i]);
        os << "},\n";
    }
    void array(const char *name, const int32_t *v, int n)
    {
        indent() << '.' << name << " = {";
        for (int i = 0; i < n; ++i) os << (i ? ", " : "") << v[i];
        os << "},\n";
    }
    void open(const char *name)
    {
        indent() << '.' << name << " = {\n";
        ++depth;
    }
    void close()
    {
        --depth;
        indent() << "},\n";
    }
    std::ostream &indent()
    {
        for (int i = 0; i < depth; ++i) os << "    ";
        return os;
    }
};

void fir_fmt(Writer &w, const char *name, const slosh_fir_q31_format &f)
{
    w.open(name);
    w.array("level_shift", f.level_shift, SLOSH_FIR_Q31_MAX_STAGES + 1);
    w.indent() << ".rate_mul = " << f.rate_mul << "u,\n";
    w.field("rate_shift", f.rate_shift);
    w.close();
}

void limits(Writer &w, const char *name, const slosh_limits_q31 &l)
{
    w.open(name);
    w.field("vel", l.vel);
    w.field("acc", l.acc);
    w.field("jerk", l.jerk);
    w.field("snap", l.snap);
    w.close();
}

void preset(Writer &w, slosh_ctrl_estimator e)
{
    if (e == SLOSH_CTRL_ESTIMATOR_CALIBRATED)
        w.indent() << ".estimator = SLOSH_CTRL_ESTIMATOR_CALIBRATED,\n";
    else if (e == SLOSH_CTRL_ESTIMATOR_PUBLISHED)
        w.indent() << ".estimator = SLOSH_CTRL_ESTIMATOR_PUBLISHED,\n";
    else
        w.field("estimator", e); /* refused by the tick's init */
}

void liquid_q31(Writer &w, const char *name, const slosh_liquid_q31 &l)
{
    w.open(name);
    w.field("rotation", l.rotation);
    w.field("rate", l.rate);
    w.array("decay", l.decay, 2);
    w.array("g1", l.g1, 2);
    w.array("g2", l.g2, 2);
    w.field("vortex_gain", l.vortex_gain);
    w.close();
}

void calibration_q31(Writer &w, const char *name, const slosh_calibration_q31 &c)
{
    w.open(name);
    w.field("spin_gain", c.spin_gain);
    w.array("drag_gain", c.drag_gain, SLOSH_MAX_MODES);
    w.field("static_correction", c.static_correction);
    w.field("axis_heights", c.axis_heights);
    w.field("static_share", c.static_share);
    w.field("fz_min", c.fz_min);
    w.field("height_gain", c.height_gain);
    w.field("residual", c.residual);
    w.close();
}

void estimator(Writer &w, const char *name, const slosh_estimator_q31_config &e)
{
    w.open(name);
    w.field("model", e.model);
    w.field("formula", e.formula);
    w.open("fmt");
    w.field("frac_bits", e.fmt.frac_bits);
    w.field("rad_to_angle", e.fmt.rad_to_angle);
    w.field("rad_to_angle_shift", e.fmt.rad_to_angle_shift);
    w.close();
    w.field("step_shift", e.step_shift);
    w.field("n_modes", e.n_modes);
    w.open("mode");
    for (int n = 0; n < SLOSH_MAX_MODES; ++n) {
        const slosh_mode_q31 &m = e.mode[n];
        w.indent() << "{.length = " << m.length << ", .inv_length = " << m.inv_length << ", .offset = " << m.offset
                   << ", .damping = " << m.damping << ", .height_gain = " << m.height_gain << "},\n";
    }
    w.close();
    w.field("vortex_gain", e.vortex_gain);
    w.close();
}

void link(Writer &w, const char *name, const slosh_ctrl_q31_estimator_link &l)
{
    w.open(name);
    w.field("f_mul", l.f_mul);
    w.field("w_mul", l.w_mul);
    w.field("dw_mul", l.dw_mul);
    w.field("f_shift", l.f_shift);
    w.field("w_shift", l.w_shift);
    w.field("dw_shift", l.dw_shift);
    w.field("eta_mul", l.eta_mul);
    w.field("eta_shift", l.eta_shift);
    w.close();
}

void real_limits(Writer &w, const char *name, const slosh_limits &l)
{
    w.open(name);
    w.real_field("vel", l.vel);
    w.real_field("acc", l.acc);
    w.real_field("jerk", l.jerk);
    w.real_field("snap", l.snap);
    w.close();
}

}  // namespace

std::string scenario_f32_source(const slosh_ctrl_config &c, const slosh_setpoint &line)
{
    Writer w;
    w.os << "/* Generated by `slosh fixed-config` from the line scenario (host_tools/lib/line_scenario.cpp):\n"
            " * do not edit; regenerate with\n"
            " *   build/host/bin/slosh fixed-config --out firmware/generated/slosh_scenario_q31.c \\\n"
            " *       --float-out firmware/generated/slosh_scenario_f32.c */\n"
            "#include \"slosh/slosh_scenario_f32.h\"\n\n"
            "const slosh_ctrl_config slosh_scenario_f32_config = {\n";
    w.os << ctrl_config_f32_fields(c);
    w.os << "};\n\nconst slosh_setpoint slosh_scenario_f32_line = {\n";
    w.real_array("target", line.target, 3);
    w.real_field("gamma", line.gamma);
    real_limits(w, "lin", line.lin);
    real_limits(w, "rot", line.rot);
    w.field("tilt", line.tilt);
    w.os << "};\n";
    return w.os.str();
}

std::string ctrl_config_f32_fields(const slosh_ctrl_config &c)
{
    Writer w;
    w.real_field("dt", c.dt);
    w.open("container");
    w.real_field("radius", c.container.radius);
    w.real_field("fill_height", c.container.fill_height);
    w.real_field("density", c.container.density);
    w.real_field("kinematic_viscosity", c.container.kinematic_viscosity);
    w.real_field("gravity", c.container.gravity);
    w.close();
    w.real_array("workspace_min", c.workspace_min, 3);
    w.real_array("workspace_max", c.workspace_max, 3);
    w.real_field("gamma_max", c.gamma_max);
    w.real_field("tilt_max", c.tilt_max);
    w.field("zero_mode_periods", c.zero_mode_periods);
    w.field("lin_order", c.lin_order);
    w.field("centre_at_pendulum", c.centre_at_pendulum);
    w.real_field("centre_height", c.centre_height);
    w.real_field("rim_height", c.rim_height);
    w.real_array("initial_position", c.initial_position, 3);
    w.real_field("initial_gamma", c.initial_gamma);
    real_limits(w, "lin", c.lin);
    real_limits(w, "rot", c.rot);
    preset(w, c.estimator);
    return w.os.str();
}

std::string scenario_q31_source(const slosh_ctrl_q31_config &c, const slosh_setpoint_q31 &line)
{
    Writer w;
    w.os << "/* Generated by `slosh fixed-config` from the line scenario (host_tools/lib/line_scenario.cpp)\n"
            " * with slosh_qdesign_ctrl: do not edit; regenerate with\n"
            " *   build/host/bin/slosh fixed-config --out firmware/generated/slosh_scenario_q31.c */\n"
            "#include \"slosh/slosh_scenario_q31.h\"\n\n"
            "const slosh_ctrl_q31_config slosh_scenario_q31_config = {\n";
    w.os << ctrl_config_q31_fields(c);
    w.os << "};\n\nconst slosh_setpoint_q31 slosh_scenario_q31_line = {\n";
    w.array("target", line.target, 3);
    w.field("gamma", line.gamma);
    limits(w, "lin", line.lin);
    limits(w, "rot", line.rot);
    w.field("tilt", line.tilt);
    w.os << "};\n";
    return w.os.str();
}

std::string ctrl_config_q31_fields(const slosh_ctrl_q31_config &c)
{
    Writer w;
    fir_fmt(w, "lin_fmt", c.lin_fmt);
    fir_fmt(w, "rot_fmt", c.rot_fmt);
    w.field("lin_order", c.lin_order);
    w.field("lin_zero_len", c.lin_zero_len);
    w.array("workspace_min", c.workspace_min, 3);
    w.array("workspace_max", c.workspace_max, 3);
    w.field("gamma_max", c.gamma_max);
    limits(w, "lin_ceiling", c.lin_ceiling);
    limits(w, "rot_ceiling", c.rot_ceiling);
    w.field("tilt_acc_limit", c.tilt_acc_limit);
    w.field("centre_height", c.centre_height);
    w.array("initial_position", c.initial_position, 3);
    w.field("initial_gamma", c.initial_gamma);
    limits(w, "lin", c.lin);
    limits(w, "rot", c.rot);
    w.open("tilt");
    const slosh_tilt_q31_format &t = c.tilt;
    w.field("acc_shift", t.acc_shift);
    w.field("jerk_shift", t.jerk_shift);
    w.field("snap_shift", t.snap_shift);
    w.field("gamma_shift", t.gamma_shift);
    w.field("dgamma_shift", t.dgamma_shift);
    w.field("ddgamma_shift", t.ddgamma_shift);
    w.field("omega_shift", t.omega_shift);
    w.field("domega_shift", t.domega_shift);
    w.field("gravity", t.gravity);
    w.field("beta_max", t.beta_max);
    w.field("gamma_to_angle", t.gamma_to_angle);
    w.field("gamma_to_angle_shift", t.gamma_to_angle_shift);
    w.close();
    estimator(w, "pmd", c.pmd);
    estimator(w, "pen", c.pen);
    link(w, "pmd_link", c.pmd_link);
    link(w, "pen_link", c.pen_link);
    w.field("eta_limit", c.eta_limit);
    preset(w, c.estimator);
    liquid_q31(w, "pmd_liquid", c.pmd_liquid);
    calibration_q31(w, "pmd_cal", c.pmd_cal);
    return w.os.str();
}

std::string c_real_literal(double v) { return Writer::real(v); }

}  // namespace slosh
