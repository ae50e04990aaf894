// planner_problem.cpp - the motion-law program: law, kinematics, planning
// models, cost and constraints with forward sensitivities (see header). The
// simulation itself is planner_simulation.inc, compiled here for the baseline
// instruction set and in planner_simulation_avx2.cpp for AVX2.
#include "planner_problem.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "planner_bspline.hpp"
#include "planner_dual.hpp"
#include "planner_simulation.hpp"

namespace slosh {
namespace planner {

LawGrid law_grid(const std::vector<double> &knots, int n_ctrl, int steps)
{
    LawGrid g;
    const int n = 2 * steps + 1;
    g.first.resize(static_cast<size_t>(n));
    g.b0.resize(static_cast<size_t>(n));
    g.b1.resize(static_cast<size_t>(n));
    g.b2.resize(static_cast<size_t>(n));
    std::vector<std::vector<double>> ders;
    for (int j = 0; j < n; ++j) {
        const double tau = static_cast<double>(j) / (2.0 * steps);
        const int span = bspline_span(knots, kLawDegree, n_ctrl, tau);
        bspline_basis(knots, kLawDegree, span, tau, 2, ders);
        const size_t J = static_cast<size_t>(j);
        g.first[J] = span - kLawDegree;
        for (size_t m = 0; m < 6; ++m) {
            g.b0[J][m] = ders[0][m];
            g.b1[J][m] = ders[1][m];
            g.b2[J][m] = ders[2][m];
        }
    }
    return g;
}

#include "planner_simulation.inc"

// The AVX2 gradient runs are instantiated in planner_simulation_avx2.cpp only.
#if SLOSH_PLANNER_AVX2_KERNEL
extern template void PlanProblem::constraints_n<8, kAvx2Kernel>(const double *, double *, double *) const;
extern template void PlanProblem::constraints_n<16, kAvx2Kernel>(const double *, double *, double *) const;
extern template void PlanProblem::constraints_n<24, kAvx2Kernel>(const double *, double *, double *) const;
extern template void PlanProblem::constraints_n<32, kAvx2Kernel>(const double *, double *, double *) const;
extern template void PlanProblem::constraints_n<48, kAvx2Kernel>(const double *, double *, double *) const;
#endif

const char *plan_model_name(PlanModel m) { return m == PlanModel::Lp ? "lp" : "pmd"; }
const char *constrain_name(Constrain c)
{
    return c == Constrain::All ? "all" : (c == Constrain::Ec ? "ec" : "ic-ec");
}

std::vector<double> container_offsets(const TraySpec &t)
{
    std::vector<double> d;
    for (int i = 0; i < t.n_containers; ++i)
        d.push_back(t.offset_x + (i - 0.5 * (t.n_containers - 1)) * t.spacing);
    return d;
}

std::vector<int> constrained_containers(const PlanSpec &spec)
{
    const int n = spec.tray.n_containers;
    std::vector<int> w;
    if (spec.constrain == Constrain::All) {
        for (int i = 0; i < n; ++i) w.push_back(i);
    } else if (spec.constrain == Constrain::Ec || n == 1) {
        w.push_back(n - 1);
    } else {
        w = {0, n - 1};
    }
    return w;
}

PlanProblem::PlanProblem(const PlanSpec &spec, double eta_plan, double residual_plan, int steps,
                         const FreePath *free_path)
    : spec_(spec), eta_plan_(eta_plan), residual_plan_(residual_plan), M_(steps), n_ctrl_(spec.law_points)
{
    if (n_ctrl_ < 8 || n_ctrl_ > 50) throw std::invalid_argument("law points must be 8..50");
    if (M_ < 10) throw std::invalid_argument("at least 10 grid steps");
    n_free_ = n_ctrl_ - 6;
    if (free_path) {
        const int np = static_cast<int>(free_path->control.size());
        if (free_path->degree < 3 || free_path->degree > 7 || np < free_path->degree + 1)
            throw std::invalid_argument("free path: degree 3..7 and at least degree + 1 control points");
        free_path_ = *free_path;
        path_knots_ = clamped_uniform_knots(np, free_path->degree);
        path_basis_ = SplineBasisTable(path_knots_, free_path->degree, np);
        n_path_ = 3 * (np - 2);
        if (1 + n_free_ + n_path_ > 48) throw std::invalid_argument("free path: at most 48 unknowns in all");
    }
    const TraySpec &tr = spec.tray;
    if (tr.theta_law == ThetaLaw::Free || !tr.theta_control.empty()) {
        const int m = tr.theta_law == ThetaLaw::Free ? tr.theta_points : static_cast<int>(tr.theta_control.size());
        if (m < 4 || m > 12) throw std::invalid_argument("rotation law: 4..12 control points");
        theta_knots_ = clamped_uniform_knots(m, 3);
        theta_basis_ = SplineBasisTable(theta_knots_, 3, m);
        if (tr.theta_control.empty()) {  // the linear law: control points at the Greville abscissae
            for (size_t j = 0; j < static_cast<size_t>(m); ++j)
                theta_ctrl_.push_back(tr.theta0 + (theta_knots_[j + 1] + theta_knots_[j + 2] + theta_knots_[j + 3]) /
                                                      3.0 * (tr.theta_end - tr.theta0));
        } else {
            if (static_cast<int>(tr.theta_control.size()) != m)
                throw std::invalid_argument("rotation law: theta_control needs theta_points control points");
            theta_ctrl_ = tr.theta_control;
        }
        for (double v : theta_ctrl_)
            if (!std::isfinite(v)) throw std::invalid_argument("rotation law: non-finite control point");
        theta_ctrl_.front() = tr.theta0;  // the ends are the given angles
        theta_ctrl_.back() = tr.theta_end;
        if (tr.theta_law == ThetaLaw::Free) n_theta_ = m - 2;
        if (1 + n_free_ + n_path_ + n_theta_ > 48) throw std::invalid_argument("at most 48 unknowns in all");
    }
    if (spec.lp_residual_modes < 1 || spec.lp_residual_modes > 5) throw std::invalid_argument("lp residual modes 1..5");
    const int modes = spec.model == PlanModel::Lp ? spec.lp_residual_modes : spec.pmd_modes;
    if (slosh_params_compute(&spec.container, modes, &params_) < 0)
        throw std::invalid_argument("container outside the model's ranges");
    knots_ = clamped_uniform_knots(n_ctrl_, kLawDegree);
    offsets_ = container_offsets(spec.tray);
    constrained_ = constrained_containers(spec);
    grid_ = std::make_shared<const LawGrid>(law_grid(knots_, n_ctrl_, M_));
    // Q = int N'''^T N''' dtau: the integrand is a polynomial of degree 4 per knot
    // interval, so 3-point Gauss-Legendre is exact.
    const size_t n = static_cast<size_t>(n_ctrl_);
    Q_.assign(n, std::vector<double>(n, 0.0));
    const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
    for (size_t k = static_cast<size_t>(kLawDegree); k + 1 < knots_.size() - static_cast<size_t>(kLawDegree); ++k) {
        const double a = knots_[k], b = knots_[k + 1];
        if (!(b > a)) continue;
        for (int q = 0; q < 3; ++q) {
            const double tau = 0.5 * (a + b) + 0.5 * (b - a) * gx[q], w = 0.5 * (b - a) * gw[q];
            const auto rows = bspline_rows(knots_, kLawDegree, n_ctrl_, tau, 3);
            for (size_t i = 0; i < n; ++i)
                for (size_t j = 0; j < n; ++j) Q_[i][j] += w * rows[3][i] * rows[3][j];
        }
    }
    // Control points of s''' (degree 2): three rounds of P'_j = p (P_{j+1} - P_j)/(u_{j+p+1} - u_{j+1}).
    std::vector<std::vector<double>> D(n, std::vector<double>(n, 0.0));
    for (size_t i = 0; i < n; ++i) D[i][i] = 1.0;
    int p = kLawDegree;
    size_t offset = 0;
    for (int round = 0; round < 3; ++round) {
        std::vector<std::vector<double>> E;
        for (size_t j = 0; j + 1 < D.size(); ++j) {
            const double den = knots_[j + offset + static_cast<size_t>(p) + 1] - knots_[j + offset + 1];
            std::vector<double> row(n, 0.0);
            for (size_t i = 0; i < n; ++i) row[i] = den > 0 ? p * (D[j + 1][i] - D[j][i]) / den : 0.0;
            E.push_back(row);
        }
        D = E;
        --p;
        ++offset;
    }
    D3_ = D;
}

int PlanProblem::n_constraints() const
{
    const int nc = static_cast<int>(constrained_.size());
    int m = M_ * nc + nc + (n_ctrl_ - 5);
    if (std::isfinite(spec_.jerk_max)) m += 2 * static_cast<int>(D3_.size());
    if (!spec_.sdot_limit.empty()) m += M_ - 1;
    return m;
}

std::vector<double> PlanProblem::control_points(const double *x) const
{
    std::vector<double> c(static_cast<size_t>(n_ctrl_), 0.0);
    for (int j = 0; j < n_ctrl_; ++j) {
        if (j >= n_ctrl_ - 3) c[static_cast<size_t>(j)] = 1.0;
        else if (j >= 3) c[static_cast<size_t>(j)] = x[1 + j - 3];
    }
    return c;
}

double PlanProblem::cost(const double *x, double *grad) const
{
    const std::vector<double> c = control_points(x);
    const size_t n = c.size();
    std::vector<double> Qc(n, 0.0);
    double cQc = 0;
    for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) Qc[i] += Q_[i][j] * c[j];
        cQc += c[i] * Qc[i];
    }
    const double T = x[0], k = spec_.jerk_weight, T5 = std::pow(T, 5);
    if (grad) {
        grad[0] = 1.0 - 5.0 * k * cQc / (T5 * T);
        for (int j = 0; j < n_free_; ++j) grad[1 + j] = 2.0 * k * Qc[static_cast<size_t>(3 + j)] / T5;
        for (int j = 0; j < n_path_ + n_theta_; ++j) grad[1 + n_free_ + j] = 0.0;
    }
    return T + k * cQc / T5;
}


namespace {

bool avx2_kernel_built_and_supported()
{
#if SLOSH_PLANNER_AVX2_KERNEL
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

std::atomic<int> g_simd_kernel{-1};  // -1: not chosen yet (the default on first use)

}  // namespace

const char *simd_kernel_name(SimdKernel k) { return k == SimdKernel::Avx2 ? "avx2" : "baseline"; }

bool simd_kernel_available(SimdKernel k) { return k == SimdKernel::Baseline || avx2_kernel_built_and_supported(); }

void set_simd_kernel(SimdKernel k)
{
    if (!simd_kernel_available(k))
        throw std::invalid_argument(std::string("planner SIMD kernel ") + simd_kernel_name(k) +
                                    ": not available on this processor or build");
    g_simd_kernel = static_cast<int>(k);
}

SimdKernel simd_kernel()
{
    int k = g_simd_kernel.load();
    if (k < 0) {  // the default, unless a set_simd_kernel() came first
        const int d = static_cast<int>(avx2_kernel_built_and_supported() ? SimdKernel::Avx2 : SimdKernel::Baseline);
        k = g_simd_kernel.compare_exchange_strong(k, d) ? d : k;
    }
    return static_cast<SimdKernel>(k);
}

template <int K>
void PlanProblem::constraints_sized(const double *x, double *c, double *grad_c) const
{
    const int np = n_params();
    if (np <= 8) return constraints_n<8, K>(x, c, grad_c);
    if (np <= 16) return constraints_n<16, K>(x, c, grad_c);
    if (np <= 24) return constraints_n<24, K>(x, c, grad_c);
    if (np <= 32) return constraints_n<32, K>(x, c, grad_c);
    return constraints_n<48, K>(x, c, grad_c);
}

void PlanProblem::constraints(const double *x, double *c, double *grad_c) const
{
    // The values alone (line searches): one Dual<1> run, nothing to vectorise.
    if (!grad_c) return constraints_n<1, kBaselineKernel>(x, c, nullptr);
#if SLOSH_PLANNER_AVX2_KERNEL
    if (simd_kernel() == SimdKernel::Avx2) return constraints_sized<kAvx2Kernel>(x, c, grad_c);
#endif
    constraints_sized<kBaselineKernel>(x, c, grad_c);
}

double PlanProblem::max_constraint(const double *x) const
{
    std::vector<double> c(static_cast<size_t>(n_constraints()));
    constraints(x, c.data(), nullptr);
    return *std::max_element(c.begin(), c.end());
}

std::vector<double> PlanProblem::fit(double (*shape)(double), double t_end) const
{
    // Least squares on 200 samples for the free control points, fixed ends moved to the right side.
    const int ns = 200;
    Eigen::MatrixXd A(ns, n_free_);
    Eigen::VectorXd b(ns);
    for (int k = 0; k < ns; ++k) {
        const double tau = (k + 0.5) / ns;
        const auto rows = bspline_rows(knots_, kLawDegree, n_ctrl_, tau, 0);
        double fixed = 0;
        for (int j = n_ctrl_ - 3; j < n_ctrl_; ++j) fixed += rows[0][static_cast<size_t>(j)];
        for (int j = 0; j < n_free_; ++j) A(k, j) = rows[0][static_cast<size_t>(3 + j)];
        b(k) = shape(tau) - fixed;
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
    std::vector<double> x(static_cast<size_t>(n_params()));
    x[0] = t_end;
    double prev = 0;
    for (int j = 0; j < n_free_; ++j) {
        prev = std::min(1.0, std::max(prev, c(j)));
        x[static_cast<size_t>(1 + j)] = prev;
    }
    for (size_t j = 1; n_path_ && j + 1 < free_path_.control.size(); ++j)
        for (size_t i = 0; i < 3; ++i) x[static_cast<size_t>(n_free_) + 3 * (j - 1) + i + 1] = free_path_.control[j][i];
    for (int j = 0; j < n_theta_; ++j) x[static_cast<size_t>(theta_index() + j)] = theta_ctrl_[static_cast<size_t>(j + 1)];
    return x;
}

std::vector<double> PlanProblem::theta_control(const double *x) const
{
    std::vector<double> tc = theta_ctrl_;
    for (int j = 0; j < n_theta_; ++j) tc[static_cast<size_t>(j + 1)] = x[theta_index() + j];
    return tc;
}

std::vector<Vec3> PlanProblem::path_control(const double *x) const
{
    std::vector<Vec3> pc = free_path_.control;
    for (size_t j = 1; n_path_ && j + 1 < pc.size(); ++j)
        for (size_t i = 0; i < 3; ++i) pc[j][i] = x[static_cast<size_t>(n_free_) + 3 * (j - 1) + i + 1];
    return pc;
}

LawValue PlanProblem::law(const double *x, double t) const
{
    const double T = x[0];
    LawValue v;
    if (t >= T) {
        v.s = 1.0;
        return v;
    }
    if (t <= 0) return v;
    const std::vector<double> c = control_points(x);
    const auto rows = bspline_rows(knots_, kLawDegree, n_ctrl_, t / T, 3);
    double d[4] = {0, 0, 0, 0};
    for (size_t k = 0; k < 4; ++k)
        for (size_t j = 0; j < c.size(); ++j) d[k] += rows[k][j] * c[j];
    v.s = d[0];
    v.ds = d[1] / T;
    v.dds = d[2] / (T * T);
    v.ddds = d[3] / (T * T * T);
    return v;
}

TrayState PlanProblem::tray(const double *x, double t) const { return tray_with(law(x, t), theta_control(x)); }

double PlanProblem::jerk_integral(const double *x) const
{
    const double k = spec_.jerk_weight, T = x[0];
    return k > 0 ? (cost(x, nullptr) - T) * std::pow(T, 5) / k : 0.0;
}

TrayState PlanProblem::tray_at(const LawValue &l) const { return tray_with(l, theta_ctrl_); }

TrayState PlanProblem::tray_with(const LawValue &l, const std::vector<double> &tc) const
{
    const PathPoint p = spec_.path.at(l.s);
    TrayState st;
    for (size_t i = 0; i < 3; ++i) {
        st.r[i] = p.r[i];
        st.v[i] = p.d1[i] * l.ds;
        st.a[i] = p.d2[i] * l.ds * l.ds + p.d1[i] * l.dds;
    }
    if (!tc.empty()) {
        const auto rows = bspline_rows(theta_knots_, 3, static_cast<int>(tc.size()), std::fmin(1.0, std::fmax(0.0, l.s)), 2);
        double d[3] = {0, 0, 0};
        for (size_t k = 0; k < 3; ++k)
            for (size_t j = 0; j < tc.size(); ++j) d[k] += rows[k][j] * tc[j];
        st.theta = d[0];
        st.dtheta = d[1] * l.ds;
        st.ddtheta = d[2] * l.ds * l.ds + d[1] * l.dds;
        return st;
    }
    const double dth = spec_.tray.theta_end - spec_.tray.theta0;
    st.theta = spec_.tray.theta0 + l.s * dth;
    st.dtheta = l.ds * dth;
    st.ddtheta = l.dds * dth;
    return st;
}

ContainerState PlanProblem::container(const TrayState &t, int i) const
{
    const double dx = offsets_[static_cast<size_t>(i)], dy = spec_.tray.offset_y;
    const double c = std::cos(t.theta), s = std::sin(t.theta);
    const double Dx = c * dx - s * dy, Dy = s * dx + c * dy;
    ContainerState o;
    o.r = {t.r[0] + Dx, t.r[1] + Dy, t.r[2]};
    o.v = {t.v[0] - t.dtheta * Dy, t.v[1] + t.dtheta * Dx, t.v[2]};
    const double w2 = t.dtheta * t.dtheta;
    o.a = {t.a[0] - t.ddtheta * Dy - w2 * Dx, t.a[1] + t.ddtheta * Dx - w2 * Dy, t.a[2]};
    return o;
}

PlanProblem::Dense PlanProblem::simulate(const double *x, int steps) const
{
    std::vector<int> all;
    for (int i = 0; i < spec_.tray.n_containers; ++i) all.push_back(i);
    Dense d;
    std::vector<std::array<double, 3>> P;
    if (n_path_)
        for (const Vec3 &v : path_control(x)) P.push_back({v[0], v[1], v[2]});
    const std::vector<double> Th = theta_control(x);
    run(control_points(x), x[0], steps, all, &d.eta, &d.residual, n_path_ ? &P : nullptr, n_theta_ ? &Th : nullptr);
    return d;
}

}  // namespace planner
}  // namespace slosh
