// joint_servo.cpp - per-axis servo loop, exact or sub-stepped (see header).
#include "joint_servo.hpp"

#include <cmath>
#include <string>

namespace slosh::sim {

using robot::RobotInputError;

namespace {

constexpr double kPi = 3.14159265358979323846;

// exp(M) of a 2x2 matrix: Taylor series (20 terms) after scaling the norm
// below 1/2, then squaring back; accurate to rounding.
Eigen::Matrix2d expm2(const Eigen::Matrix2d &M)
{
    int squarings = 0;
    double n = M.cwiseAbs().rowwise().sum().maxCoeff();
    while (n > 0.5) {
        n *= 0.5;
        ++squarings;
    }
    const Eigen::Matrix2d A = M / std::ldexp(1.0, squarings);
    Eigen::Matrix2d term = Eigen::Matrix2d::Identity(), sum = term;
    for (int k = 1; k <= 20; ++k) {
        term = term * A / k;
        sum += term;
    }
    for (int k = 0; k < squarings; ++k) sum = sum * sum;
    return sum;
}

bool finite(const Joints &q)
{
    for (double x : q)
        if (!std::isfinite(x)) return false;
    return true;
}

}  // namespace

bool JointState::any_flag() const
{
    for (const AxisFlags &f : flags)
        if (f.position_limit || f.velocity_saturated || f.acceleration_saturated) return true;
    return false;
}

ServoConfig ServoConfig::defaults(const std::array<robot::JointLimit, 6> &limits)
{
    ServoConfig c;
    for (int i = 0; i < 6; ++i) {
        c.wn[i] = 2 * kPi * 10;
        c.zeta[i] = 1;
        c.amax[i] = limits[i].vmax / 0.25;
    }
    return c;
}

JointServo::JointServo(const ServoConfig &cfg, const std::array<robot::JointLimit, 6> &limits, const Joints &q0)
    : cfg_(cfg), lim_(limits)
{
    if (!(cfg.dt > 0 && cfg.dt <= 1)) throw RobotInputError("servo: dt must lie in (0, 1] s");
    if (!(cfg.velocity_feedforward >= 0 && cfg.velocity_feedforward <= 1))
        throw RobotInputError("servo: velocity feed-forward must lie in [0, 1]");
    if (cfg.delay_ticks < 0 || cfg.delay_ticks > 1000) throw RobotInputError("servo: delay must lie in 0...1000 ticks");
    if (cfg.substeps < 1 || cfg.substeps > 10000) throw RobotInputError("servo: substeps must lie in 1...10000");
    for (int i = 0; i < 6; ++i) {
        const std::string axis = "servo axis " + std::to_string(i + 1) + ": ";
        if (!(cfg.wn[i] > 0 && std::isfinite(cfg.wn[i]))) throw RobotInputError(axis + "wn must be finite and > 0");
        if (!(cfg.zeta[i] > 0 && std::isfinite(cfg.zeta[i])))
            throw RobotInputError(axis + "zeta must be finite and > 0");
        if (!(cfg.amax[i] > 0)) throw RobotInputError(axis + "amax must be > 0 (may be infinite)");
        if (!(limits[i].vmax > 0) || !(limits[i].lo < limits[i].hi))
            throw RobotInputError(axis + "limits must have vmax > 0 and lo < hi");
        Eigen::Matrix2d A;
        A << 0, 1, -cfg.wn[i] * cfg.wn[i], -2 * cfg.zeta[i] * cfg.wn[i];
        phi_[i] = expm2(A * cfg.dt);
    }
    if (!finite(q0)) throw RobotInputError("servo: initial joints not finite");
    s_.q = q0;
    hist_.assign(static_cast<size_t>(cfg.delay_ticks) + 2, q0);
}

const Joints &JointServo::past(int k) const
{
    const size_t n = hist_.size();
    return hist_[(head_ + n - static_cast<size_t>(k)) % n];
}

const JointState &JointServo::step(const Joints &c)
{
    if (!finite(c)) throw RobotInputError("servo: joint command not finite");
    head_ = (head_ + 1) % hist_.size();
    hist_[head_] = c;
    const int D = cfg_.delay_ticks;
    for (int i = 0; i < 6; ++i) {
        const double r0 = past(D + 1)[i], r1 = past(D)[i];
        step_axis(i, r0, (r1 - r0) / cfg_.dt);
    }
    return s_;
}

void JointServo::step_axis(int i, double r0, double slope)
{
    const double w = cfg_.wn[i], z = cfg_.zeta[i], kff = cfg_.velocity_feedforward, dt = cfg_.dt;
    const double vmax = lim_[i].vmax, amax = cfg_.amax[i], lo = lim_[i].lo, hi = lim_[i].hi;
    double &q = s_.q[i], &v = s_.qd[i];
    const double v_start = v;
    AxisFlags &f = s_.flags[i];
    f = AxisFlags{};

    // Exact step: e = r - q - ep with the constant particular error ep.
    const double ep = 2 * z * (1 - kff) * slope / w;
    const Eigen::Vector2d e0(r0 - q - ep, slope - v);
    const Eigen::Vector2d e1 = phi_[i] * e0;
    const double acc0 = w * w * e0(0) + 2 * z * w * e0(1);
    const double q1 = r0 + slope * dt - ep - e1(0), v1 = slope - e1(1), a1 = w * w * e1(0) + 2 * z * w * e1(1);
    if (std::fabs(v1) <= vmax && std::fabs(acc0) <= amax && std::fabs(a1) <= amax && q1 >= lo && q1 <= hi) {
        q = q1;
        v = v1;
        s_.qdd[i] = (v1 - v_start) / dt;
        return;
    }

    // A limit engages: sub-steps with constant, clamped acceleration.
    const int n = cfg_.substeps;
    const double h = dt / n;
    for (int j = 0; j < n; ++j) {
        const double r = r0 + slope * (j * h);
        double u = w * w * (r - q) + 2 * z * w * (kff * slope - v);
        if (std::fabs(u) > amax) {
            u = std::copysign(amax, u);
            f.acceleration_saturated = true;
        }
        const double vn = v + u * h;
        if (std::fabs(vn) > vmax) {
            // Accelerate to the limit, then coast at it for the rest of the sub-step.
            const double vl = std::copysign(vmax, vn);
            const double t1 = std::fabs(v) < vmax ? (vl - v) / u : 0.0;
            q += v * t1 + 0.5 * u * t1 * t1 + vl * (h - t1);
            v = vl;
            f.velocity_saturated = true;
        } else {
            q += v * h + 0.5 * u * h * h;
            v = vn;
        }
        if (q > hi || q < lo) {
            q = q > hi ? hi : lo;
            if ((q == hi && v > 0) || (q == lo && v < 0)) v = 0;
            f.position_limit = true;
        }
    }
    s_.qdd[i] = (v - v_start) / dt;
}

}  // namespace slosh::sim
