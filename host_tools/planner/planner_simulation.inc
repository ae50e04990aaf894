// planner_simulation.inc - the planning model's simulation on doubles and on Dual numbers
// (values and forward sensitivities), included inside namespace slosh::planner by two
// translation units: planner_problem.cpp (the baseline instruction set: every run) and
// planner_simulation_avx2.cpp (the gradient runs again, compiled for AVX2). The kernels
// below are in an unnamed namespace, so each unit has its own; the members are templates
// on the kernel tag K (planner_simulation.hpp), so the two units never instantiate the
// same function. It includes nothing: in the AVX2 unit a header included here would be
// compiled for AVX2 (its inline functions shared with the baseline code); planner_problem.cpp
// and planner_simulation_avx2.cpp include what it needs first.

namespace {

constexpr double kEps = 1e-7;  // [m] smoothing of |q| at q = 0 (adds at most kEps to a radius)

template <class S>
struct Excite {
    S ax, ay, az;       // Lp: world acceleration of the container base centre
    S w, dw;            // PMD: theta_dot, theta_ddot
    S fx, fy, fz;       // PMD: the specific force in the tray frame (R^T (a + g e_z))
};

template <class S>
using State4 = std::array<S, 4>;

// One classical RK4 step of a mode, y' = (y2, y3, f(y, e)), on Dual numbers with
// the value and gradient loops written out (the operator form builds a 49-double
// temporary per product: the Lp step was a third of a way-volume solve, the PMD
// right-hand side a third of a PMD joint solve): e0, eh, e1 the excitation at the
// step's start, middle and end, h the step; accel(t, e, d) writes d[2], d[3]
// (value and gradient) for the state t.
template <int N, class Accel>
void rk4_fused(State4<Dual<N>> &y, const Excite<Dual<N>> &e0, const Excite<Dual<N>> &eh,
               const Excite<Dual<N>> &e1, const Dual<N> &h, const Accel &accel)
{
    using D = Dual<N>;
    auto f = [&](const State4<D> &t, const Excite<D> &e, State4<D> &d) {
        d[0] = t[2];
        d[1] = t[3];
        accel(t, e, d);
    };
    // t = y + w h d
    auto stage = [&](const State4<D> &d, double w, State4<D> &t) {
        const double hv = w * h.v;
        for (size_t r = 0; r < 4; ++r) {
            t[r].v = y[r].v + hv * d[r].v;
            const double dv = w * d[r].v;
            for (int i = 0; i < N; ++i) t[r].g[i] = y[r].g[i] + hv * d[r].g[i] + dv * h.g[i];
        }
    };
    State4<D> k1, k2, k3, k4, t;
    f(y, e0, k1);
    stage(k1, 0.5, t);
    f(t, eh, k2);
    stage(k2, 0.5, t);
    f(t, eh, k3);
    stage(k3, 1.0, t);
    f(t, e1, k4);
    const double h6 = h.v / 6.0;
    for (size_t r = 0; r < 4; ++r) {
        const double sv = k1[r].v + 2.0 * k2[r].v + 2.0 * k3[r].v + k4[r].v;
        y[r].v += h6 * sv;
        for (int i = 0; i < N; ++i)
            y[r].g[i] += h6 * (k1[r].g[i] + 2.0 * k2[r].g[i] + 2.0 * k3[r].g[i] + k4[r].g[i]) + sv * h.g[i] / 6.0;
    }
}

// A mode of the Lp model (thesis eq. 2.45),
//   q_dd = -omega^2 q - c q_d - a - k q a_z   (per horizontal coordinate).
// Dual<0> is the plain double run.
template <int N>
void lp_rk4_step(State4<Dual<N>> &y, const Excite<Dual<N>> &e0, const Excite<Dual<N>> &eh,
                 const Excite<Dual<N>> &e1, const Dual<N> &h, double om2, double c, double k)
{
    rk4_fused(y, e0, eh, e1, h, [&](const State4<Dual<N>> &t, const Excite<Dual<N>> &e, State4<Dual<N>> &d) {
        const double a = om2 + k * e.az.v, kx = k * t[0].v, ky = k * t[1].v;
        d[2].v = -a * t[0].v - c * t[2].v - e.ax.v;
        d[3].v = -a * t[1].v - c * t[3].v - e.ay.v;
        for (int i = 0; i < N; ++i) {
            d[2].g[i] = -a * t[0].g[i] - c * t[2].g[i] - e.ax.g[i] - kx * e.az.g[i];
            d[3].g[i] = -a * t[1].g[i] - c * t[3].g[i] - e.ay.g[i] - ky * e.az.g[i];
        }
    });
}

// The accelerations of a PMD mode (slosh_mode.h, PMD surface, R = Rz(theta),
// w = [0, 0, theta_dot]) at state (x, y, u, v) = (q, q_dot) for the specific force
// (fx, fy, fz) in the tray frame, theta_dot w, theta_ddot dw, pendulum length l,
// damping c = 2 zeta omega; on any scalar type.
template <class T>
void pmd_accel(const T &x, const T &y, const T &u, const T &v, const T &fx, const T &fy, const T &fz, const T &w,
               const T &dw, double l, double c, T &ax, T &ay)
{
    const T Ax = fx - dw * y - w * w * x - 2.0 * w * v;
    const T Ay = fy + dw * x - w * w * y + 2.0 * w * u;
    const T Az = fz + (u * u + v * v) / l;
    const T bx = Ax + x * Az / l, by = Ay + y * Az / l;
    const T k = (x * bx + y * by) / (l * l + x * x + y * y);
    ax = -(bx - x * k) - c * u;
    ay = -(by - y * k) - c * v;
}

// The partial derivatives of pmd_accel's (ax, ay) in its nine inputs, in the
// order x, y, u, v, fx, fy, fz, w, dw (differentiated by hand; the gradient tests
// compare the result with finite differences):
//   A = (fx - dw y - w^2 x - 2 w v, fy + dw x - w^2 y + 2 w u),  Az = fz + (u^2 + v^2)/l,
//   b = A + (x, y) Az/l,  k = (x bx + y by)/D,  D = l^2 + x^2 + y^2,
//   (ax, ay) = -b + (x, y) k - c (u, v).
inline void pmd_accel_partials(const double in[9], double l, double c, double gx[9], double gy[9])
{
    const double x = in[0], y = in[1], u = in[2], v = in[3], fx = in[4], fy = in[5], fz = in[6], w = in[7],
                 dw = in[8];
    const double w2 = w * w, Az = fz + (u * u + v * v) / l, p = Az / l, qx = x / l, qy = y / l;
    const double bx = fx - dw * y - w2 * x - 2.0 * w * v + x * p, by = fy + dw * x - w2 * y + 2.0 * w * u + y * p;
    const double D = l * l + x * x + y * y, k = (x * bx + y * by) / D;
    const double dAz[9] = {0, 0, 2.0 * u / l, 2.0 * v / l, 0, 0, 1, 0, 0};
    double dbx[9] = {-w2 + p, -dw, 0, -2.0 * w, 1, 0, 0, -2.0 * w * x - 2.0 * v, -y};
    double dby[9] = {dw, -w2 + p, 2.0 * w, 0, 0, 1, 0, -2.0 * w * y + 2.0 * u, x};
    for (int j = 0; j < 9; ++j) {
        dbx[j] += qx * dAz[j];
        dby[j] += qy * dAz[j];
    }
    for (int j = 0; j < 9; ++j) {
        // dk = (dN - k dD) / D,  dN = x dbx + y dby + bx dx + by dy,  dD = 2 x dx + 2 y dy
        double dk = x * dbx[j] + y * dby[j];
        if (j == 0) dk += bx - 2.0 * k * x;
        if (j == 1) dk += by - 2.0 * k * y;
        dk /= D;
        gx[j] = -dbx[j] + x * dk;
        gy[j] = -dby[j] + y * dk;
    }
    gx[0] += k;
    gy[1] += k;
    gx[2] -= c;
    gy[3] -= c;
}

// A PMD mode: the accelerations' partial derivatives in their nine inputs (state,
// force, rotation rates), the gradient their combination with the inputs'
// gradients (18 products per parameter instead of some 50 Dual<N> operations). The
// values are the plain double run's bit for bit (the operator form divided a Dual by
// a double as a product with the reciprocal: up to 2.3e-13 relative apart).
template <int N>
void pmd_rk4_step(State4<Dual<N>> &y, const Excite<Dual<N>> &e0, const Excite<Dual<N>> &eh,
                  const Excite<Dual<N>> &e1, const Dual<N> &h, double l, double c)
{
    rk4_fused(y, e0, eh, e1, h, [&](const State4<Dual<N>> &t, const Excite<Dual<N>> &e, State4<Dual<N>> &d) {
        const Dual<N> *in[9] = {&t[0], &t[1], &t[2], &t[3], &e.fx, &e.fy, &e.fz, &e.w, &e.dw};
        double val[9], ax[9], ay[9];
        for (int j = 0; j < 9; ++j) val[j] = in[j]->v;
        pmd_accel(val[0], val[1], val[2], val[3], val[4], val[5], val[6], val[7], val[8], l, c, d[2].v, d[3].v);
        pmd_accel_partials(val, l, c, ax, ay);
        for (size_t i = 0; i < static_cast<size_t>(N); ++i) {
            double gx = 0.0, gy = 0.0;
            for (int j = 0; j < 9; ++j) {
                const double gi = in[j]->g[i];
                gx += ax[j] * gi;
                gy += ay[j] * gi;
            }
            d[2].g[i] = gx;
            d[3].g[i] = gy;
        }
    });
}

// The plain double run: the same step on Dual<0>.
inline void lp_rk4_step(State4<double> &y, const Excite<double> &e0, const Excite<double> &eh,
                        const Excite<double> &e1, double h, double om2, double c, double k)
{
    auto dual = [](const Excite<double> &e) {
        Excite<Dual<0>> d;
        d.ax = e.ax;
        d.ay = e.ay;
        d.az = e.az;
        return d;
    };
    State4<Dual<0>> z;
    for (size_t r = 0; r < 4; ++r) z[r] = y[r];
    lp_rk4_step<0>(z, dual(e0), dual(eh), dual(e1), Dual<0>(h), om2, c, k);
    for (size_t r = 0; r < 4; ++r) y[r] = z[r].v;
}

}  // namespace

template <class S, int K>
void PlanProblem::run(const std::vector<S> &c, const S &T, int steps, const std::vector<int> &which,
                      std::vector<std::vector<S>> *eta, std::vector<S> *residual,
                      const std::vector<std::array<S, 3>> *P, const std::vector<S> *Th) const
{
    using std::cos;
    using std::sin;
    using std::sqrt;
    LawGrid local;
    if (steps != M_) local = law_grid(knots_, n_ctrl_, steps);
    const LawGrid &grid = steps == M_ ? *grid_ : local;
    const double g = spec_.container.gravity, R = spec_.container.radius;
    const double dtheta = spec_.tray.theta_end - spec_.tray.theta0;
    const bool lp = spec_.model == PlanModel::Lp;
    const int modes = lp ? spec_.lp_residual_modes : spec_.pmd_modes;
    const int height_modes = lp ? 1 : modes;  // Lp: mode 1 during the motion (thesis L_p)
    const size_t nw = which.size();
    const S dt = T / static_cast<double>(steps);
    const S iT = 1.0 / T, iT2 = iT * iT;

    SplineBasisTable::Rows pders, tders;
    // Dual runs on a free path: for each control point and axis, the one entry of its
    // gradient (an unknown of the solve: a unit vector), kConstantGradient (none) or
    // kGeneralGradient (any other gradient: every entry is used).
    constexpr int kConstantGradient = -1, kGeneralGradient = -2;
    std::vector<std::array<int, 3>> p_unit;
    if constexpr (!std::is_same<S, double>::value) {
        if (P) {
            p_unit.resize(P->size());
            for (size_t j = 0; j < P->size(); ++j)
                for (size_t i = 0; i < 3; ++i) {
                    int unit = kConstantGradient;
                    for (size_t k = 0; k < (*P)[j][i].g.size(); ++k) {
                        const double gk = (*P)[j][i].g[k];
                        if (gk == 0.0) continue;
                        unit = (unit == kConstantGradient && gk == 1.0) ? static_cast<int>(k) : kGeneralGradient;
                        if (unit == kGeneralGradient) break;
                    }
                    p_unit[j][i] = unit;
                }
        }
    }
    const int nt = static_cast<int>(theta_ctrl_.size());
    // Tray excitation at grid point j, for container offset d (tray frame).
    auto excite_tray = [&](int j, std::array<S, 3> &acc, S &th, S &w, S &dw) {
        const size_t J = static_cast<size_t>(j);
        S s = 0.0, s1 = 0.0, s2 = 0.0;
        for (size_t m = 0; m < 6; ++m) {
            const S &cj = c[static_cast<size_t>(grid.first[J]) + m];
            s += grid.b0[J][m] * cj;
            s1 += grid.b1[J][m] * cj;
            s2 += grid.b2[J][m] * cj;
        }
        const S sd = s1 * iT, sdd = s2 * iT2;
        const double sv = value_of(s);
        const S ds = s - sv;  // carries the gradient of s, value 0
        if (P) {  // free path: r^(k)(s) = sum_j N_j^(k)(s) P_j, its gradient in P exact
            const double sc = std::fmin(1.0, std::fmax(0.0, sv));
            const int deg = free_path_.degree;
            const int span = path_basis_.eval(sc, pders);
            if constexpr (!std::is_same<S, double>::value) {
                // Dual runs: acc_i = r2 sd^2 + r1 sdd with r1 = d1 + d2 ds, r2 = d2 + d3 ds (ds
                // of value 0) written out: its gradient is A s' + B sd' + C sdd' + sum_m
                // (sd^2 N''_m + sdd N'_m) P_m' with A = d3 sd^2 + d2 sdd, B = 2 d2 sd, C = d1
                // (one pass over the parameters instead of some 25; the same value).
                const double sdv = sd.v, sddv = sdd.v;
                for (size_t i = 0; i < 3; ++i) {
                    const S *pm[8];  // degree <= 7 (Path::spline)
                    double d1 = 0.0, d2 = 0.0, d3 = 0.0, wm[8];
                    for (int m = 0; m <= deg; ++m) {
                        const size_t M = static_cast<size_t>(m);
                        pm[M] = &(*P)[static_cast<size_t>(span - deg + m)][i];
                        d1 += pders[1][M] * pm[M]->v;
                        d2 += pders[2][M] * pm[M]->v;
                        d3 += pders[3][M] * pm[M]->v;
                        wm[M] = sdv * sdv * pders[2][M] + sddv * pders[1][M];
                    }
                    const double r1 = d1 + d2 * 0.0, r2 = d2;
                    acc[i].v = r2 * sdv * sdv + r1 * sddv;
                    const double A = d3 * sdv * sdv + d2 * sddv, B = 2.0 * d2 * sdv, C = d1;
                    for (size_t k = 0; k < acc[i].g.size(); ++k) acc[i].g[k] = A * s.g[k] + B * sd.g[k] + C * sdd.g[k];
                    // The control points' terms, in the same order per parameter: a point that
                    // is one unknown (its gradient a unit vector) adds wm to that entry alone.
                    for (int m = 0; m <= deg; ++m) {
                        const int unit = p_unit[static_cast<size_t>(span - deg + m)][i];
                        if (unit >= 0) {
                            acc[i].g[static_cast<size_t>(unit)] += wm[m];
                        } else if (unit == kGeneralGradient) {
                            for (size_t k = 0; k < acc[i].g.size(); ++k) acc[i].g[k] += wm[m] * pm[m]->g[k];
                        }
                    }
                }
            } else
            for (size_t i = 0; i < 3; ++i) {
                S d1 = 0.0, d2 = 0.0, d3 = 0.0;
                for (int m = 0; m <= deg; ++m) {
                    const S &pj = (*P)[static_cast<size_t>(span - deg + m)][i];
                    const size_t M = static_cast<size_t>(m);
                    d1 += pders[1][M] * pj;
                    d2 += pders[2][M] * pj;
                    d3 += pders[3][M] * pj;
                }
                const S r1 = d1 + d2 * ds;
                const S r2 = d2 + d3 * ds;
                acc[i] = r2 * sd * sd + r1 * sdd;
            }
        } else {
            const PathPoint pp = spec_.path.at(sv);
            for (size_t i = 0; i < 3; ++i) {
                const S r1 = pp.d1[i] + pp.d2[i] * ds;
                const S r2 = pp.d2[i] + pp.d3[i] * ds;
                acc[i] = r2 * sd * sd + r1 * sdd;
            }
        }
        if (nt) {  // theta(s) spline: theta^(k)(s) exact to first order in s as the path's
            const double sc = std::fmin(1.0, std::fmax(0.0, sv));
            const int span = theta_basis_.eval(sc, tders);
            S t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0;
            for (int m = 0; m <= 3; ++m) {
                const size_t idx = static_cast<size_t>(span - 3 + m), M = static_cast<size_t>(m);
                const S q = Th ? (*Th)[idx] : S(theta_ctrl_[idx]);
                t0 += tders[0][M] * q;
                t1 += tders[1][M] * q;
                t2 += tders[2][M] * q;
                t3 += tders[3][M] * q;
            }
            th = t0 + t1 * ds;
            const S th1 = t1 + t2 * ds, th2 = t2 + t3 * ds;
            w = th1 * sd;
            dw = th2 * sd * sd + th1 * sdd;
        } else {
            th = spec_.tray.theta0 + s * dtheta;
            w = sd * dtheta;
            dw = sdd * dtheta;
        }
    };
    // Excitation of the watched containers at grid point j: Lp the world acceleration
    // (ax, ay, az), PMD the tray-frame force (fx, fy, fz) and the rotation rates.
    auto excite = [&](int j, std::vector<Excite<S>> &out, S &w_out) {
        std::array<S, 3> acc;
        S th, w, dw;
        excite_tray(j, acc, th, w, dw);
        w_out = w;
        if constexpr (!std::is_same<S, double>::value) {
            // Dual runs: the values as below, the gradients written out (one pass per
            // container): with D = R(theta) d, a = acc - dw J D - w^2 D (J the quarter turn),
            //   a' = acc' - dw' J D - 2 w w' D + (w^2 D - dw J D)_theta-turned theta',
            // and f = R^T a: f' = R^T a' + (f_y, -f_x) theta'.
            const double ctv = std::cos(th.v), stv = std::sin(th.v), w2v = w.v * w.v;
            for (size_t q = 0; q < nw; ++q) {
                const double dx = offsets_[static_cast<size_t>(which[q])], dy = spec_.tray.offset_y;
                const double Dx = ctv * dx - stv * dy, Dy = stv * dx + ctv * dy;
                const double axv = acc[0].v - dw.v * Dy - w2v * Dx, ayv = acc[1].v + dw.v * Dx - w2v * Dy;
                const double tx = w2v * Dy - dw.v * Dx, ty = -dw.v * Dy - w2v * Dx;  // d(ax, ay)/dtheta
                const double kx = 2.0 * w.v * Dx, ky = 2.0 * w.v * Dy;
                Excite<S> &e = out[q];
                if (lp) {
                    e.ax.v = axv;
                    e.ay.v = ayv;
                    e.az = acc[2];
                    for (size_t i = 0; i < th.g.size(); ++i) {
                        e.ax.g[i] = acc[0].g[i] - Dy * dw.g[i] - kx * w.g[i] + tx * th.g[i];
                        e.ay.g[i] = acc[1].g[i] + Dx * dw.g[i] - ky * w.g[i] + ty * th.g[i];
                    }
                } else {
                    const double fxv = ctv * axv + stv * ayv, fyv = ctv * ayv - stv * axv;
                    e.fx.v = fxv;
                    e.fy.v = fyv;
                    e.fz = acc[2] + g;
                    e.w = w;
                    e.dw = dw;
                    for (size_t i = 0; i < th.g.size(); ++i) {
                        const double ax = acc[0].g[i] - Dy * dw.g[i] - kx * w.g[i] + tx * th.g[i];
                        const double ay = acc[1].g[i] + Dx * dw.g[i] - ky * w.g[i] + ty * th.g[i];
                        e.fx.g[i] = ctv * ax + stv * ay + fyv * th.g[i];
                        e.fy.g[i] = ctv * ay - stv * ax - fxv * th.g[i];
                    }
                }
            }
        } else {
            const S ct = cos(th), st = sin(th);
            const S w2 = w * w;
            for (size_t q = 0; q < nw; ++q) {
                const double dx = offsets_[static_cast<size_t>(which[q])], dy = spec_.tray.offset_y;
                const S Dx = ct * dx - st * dy, Dy = st * dx + ct * dy;
                Excite<S> &e = out[q];
                e.ax = acc[0] - dw * Dy - w2 * Dx;
                e.ay = acc[1] + dw * Dx - w2 * Dy;
                e.az = acc[2];
                e.w = w;
                e.dw = dw;
                if (!lp) {
                    e.fx = ct * e.ax + st * e.ay;
                    e.fy = ct * e.ay - st * e.ax;
                    e.fz = e.az + g;
                }
            }
        }
    };

    // Right-hand side of mode n of the PMD model (the plain double run; the Dual runs
    // step by pmd_rk4_step, the Lp model's modes by lp_rk4_step).
    auto rhs = [&](int n, const State4<S> &y, const Excite<S> &e) {
        const slosh_mode_params &mp = params_.mode[n];
        State4<S> d;
        d[0] = y[2];
        d[1] = y[3];
        pmd_accel(y[0], y[1], y[2], y[3], e.fx, e.fy, e.fz, e.w, e.dw, mp.length, 2.0 * mp.zeta * mp.omega, d[2], d[3]);
        return d;
    };
    // Height map per mode: thesis (2.19) for Lp, Table 1 / (2.18) for PMD.
    auto map_coeff = [&](int n) {
        const slosh_mode_params &mp = params_.mode[n];
        return lp && n == 0 ? 4.0 * spec_.container.fill_height * mp.mass / (params_.liquid_mass * R)
                            : 2.0 * R * mp.omega * mp.omega / (g * (mp.xi * mp.xi - 1.0));
    };
    auto height = [&](const std::vector<State4<S>> &st, const S &w) {
        S h = 0.0;
        for (int n = 0; n < height_modes; ++n) {
            const State4<S> &y = st[static_cast<size_t>(n)];
            h += map_coeff(n) * sqrt(y[0] * y[0] + y[1] * y[1] + kEps * kEps);
        }
        if (lp) h += R * R * w * w / (4.0 * g);
        return h;
    };

    if (eta) eta->assign(nw, std::vector<S>(static_cast<size_t>(steps + 1), S(0.0)));
    if (residual) residual->assign(nw, S(0.0));
    std::vector<std::vector<State4<S>>> st(nw, std::vector<State4<S>>(static_cast<size_t>(modes)));
    for (auto &c_states : st)
        for (auto &y : c_states) y.fill(S(0.0));
    std::vector<Excite<S>> e0(nw), eh(nw), e1(nw);
    S w0, wh, w1;
    excite(0, e0, w0);
    if (eta)
        for (size_t q = 0; q < nw; ++q) (*eta)[q][0] = height(st[q], w0);
    for (int k = 0; k < steps; ++k) {
        excite(2 * k + 1, eh, wh);
        excite(2 * k + 2, e1, w1);
        for (size_t q = 0; q < nw; ++q) {
            for (int n = 0; n < modes; ++n) {
                State4<S> &y = st[q][static_cast<size_t>(n)];
                if (lp) {
                    const double om = params_.mode[n].omega;
                    lp_rk4_step(y, e0[q], eh[q], e1[q], dt, om * om, 2.0 * params_.mode[n].zeta * om, om * om / g);
                    continue;
                }
                if constexpr (!std::is_same<S, double>::value) {
                    const slosh_mode_params &mp = params_.mode[n];
                    pmd_rk4_step(y, e0[q], eh[q], e1[q], dt, mp.length, 2.0 * mp.zeta * mp.omega);
                } else {
                    const State4<S> k1 = rhs(n, y, e0[q]);
                    State4<S> t;
                    for (size_t i = 0; i < 4; ++i) t[i] = y[i] + 0.5 * dt * k1[i];
                    const State4<S> k2 = rhs(n, t, eh[q]);
                    for (size_t i = 0; i < 4; ++i) t[i] = y[i] + 0.5 * dt * k2[i];
                    const State4<S> k3 = rhs(n, t, eh[q]);
                    for (size_t i = 0; i < 4; ++i) t[i] = y[i] + dt * k3[i];
                    const State4<S> k4 = rhs(n, t, e1[q]);
                    for (size_t i = 0; i < 4; ++i) y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            if (eta) (*eta)[q][static_cast<size_t>(k + 1)] = height(st[q], w1);
        }
        std::swap(e0, e1);
    }
    if (residual) {
        for (size_t q = 0; q < nw; ++q) {
            // Free damped oscillation after t_end: q(t) = e^{-sigma t}(a cos w_d t + b sin w_d t).
            S r = 0.0;
            for (int n = 0; n < modes; ++n) {
                const State4<S> &y = st[q][static_cast<size_t>(n)];
                const slosh_mode_params &mp = params_.mode[n];
                const double sigma = mp.zeta * mp.omega, wd = mp.omega * std::sqrt(1.0 - mp.zeta * mp.zeta);
                const S bx = (y[2] + sigma * y[0]) / wd, by = (y[3] + sigma * y[1]) / wd;
                const S aa = y[0] * y[0] + y[1] * y[1], bb = bx * bx + by * by, ab = y[0] * bx + y[1] * by;
                const S lam = 0.5 * (aa + bb + sqrt((aa - bb) * (aa - bb) + 4.0 * ab * ab + kEps * kEps * kEps * kEps));
                r += map_coeff(n) * sqrt(lam + kEps * kEps);
            }
            (*residual)[q] = r;
        }
    }
}

template <int N, int K>
void PlanProblem::constraints_n(const double *x, double *cv, double *grad) const
{
    using D = Dual<N>;
    const int np = n_params();
    std::vector<D> c(static_cast<size_t>(n_ctrl_));
    for (int j = 0; j < n_ctrl_; ++j) {
        if (j >= n_ctrl_ - 3) c[static_cast<size_t>(j)] = D(1.0);
        else if (j >= 3) c[static_cast<size_t>(j)] = grad ? D::variable(x[1 + j - 3], 1 + j - 3) : D(x[1 + j - 3]);
        else c[static_cast<size_t>(j)] = D(0.0);
    }
    const D T = grad ? D::variable(x[0], 0) : D(x[0]);
    std::vector<std::array<D, 3>> P;
    if (n_path_) {
        const std::vector<Vec3> pc = path_control(x);
        P.resize(pc.size());
        for (size_t j = 0; j < pc.size(); ++j)
            for (size_t i = 0; i < 3; ++i) {
                const int k = 1 + n_free_ + 3 * (static_cast<int>(j) - 1) + static_cast<int>(i);
                const bool free = j > 0 && j + 1 < pc.size();
                P[j][i] = free && grad ? D::variable(pc[j][i], k) : D(pc[j][i]);
            }
    }
    std::vector<D> Th;
    if (n_theta_) {
        const std::vector<double> tc = theta_control(x);
        for (size_t j = 0; j < tc.size(); ++j) {
            const bool free = j > 0 && j + 1 < tc.size();
            Th.push_back(free && grad ? D::variable(tc[j], theta_index() + static_cast<int>(j) - 1) : D(tc[j]));
        }
    }
    std::vector<std::vector<D>> eta;
    std::vector<D> res;
    run<D, K>(c, T, M_, constrained_, &eta, &res, n_path_ ? &P : nullptr, n_theta_ ? &Th : nullptr);
    size_t m = 0;
    auto put = [&](const D &v) {
        cv[m] = v.v;
        if (grad)
            for (int i = 0; i < np; ++i) grad[m * static_cast<size_t>(np) + static_cast<size_t>(i)] = v.g[static_cast<size_t>(i)];
        ++m;
    };
    for (int k = 1; k <= M_; ++k)
        for (size_t q = 0; q < eta.size(); ++q) put(eta[q][static_cast<size_t>(k)] / eta_plan_ - 1.0);
    for (const D &r : res) put(r / residual_plan_ - 1.0);
    if (std::isfinite(spec_.jerk_max)) {
        const D lim = spec_.jerk_max * T * T * T;
        for (const auto &row : D3_) {
            D v = 0.0;
            for (size_t i = 0; i < row.size(); ++i)
                if (row[i] != 0.0) v += row[i] * c[i];
            put(v / lim - 1.0);
            put(-v / lim - 1.0);
        }
    }
    for (int j = 2; j <= n_ctrl_ - 4; ++j)
        put((c[static_cast<size_t>(j)] - c[static_cast<size_t>(j + 1)]) * static_cast<double>(n_ctrl_));
    if (!spec_.sdot_limit.empty()) {
        const std::vector<double> &S = spec_.sdot_limit_s, &L = spec_.sdot_limit;
        for (int k = 1; k < M_; ++k) {
            const size_t J = static_cast<size_t>(2 * k);
            D s = 0.0, s1 = 0.0;
            for (size_t q = 0; q < 6; ++q) {
                const D &cj = c[static_cast<size_t>(grid_->first[J]) + q];
                s += grid_->b0[J][q] * cj;
                s1 += grid_->b1[J][q] * cj;
            }
            // sdot_max(s), linear between the table's samples.
            const double sv = std::fmin(S.back(), std::fmax(S.front(), s.v));
            size_t i = static_cast<size_t>(std::upper_bound(S.begin(), S.end(), sv) - S.begin());
            i = std::min(std::max<size_t>(i, 1), S.size() - 1);
            const double slope = (L[i] - L[i - 1]) / (S[i] - S[i - 1]);
            const D lim = L[i - 1] + slope * (s - S[i - 1]);
            put(s1 / (T * lim) - 1.0);
        }
    }
}
