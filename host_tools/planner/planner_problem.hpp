// planner_problem.hpp - the time-optimal motion-law problem on an assigned
// path (thesis eq. 3.13) as a finite-dimensional program for NLopt.
//
// Tray: n_c identical upright containers in a row on the tray's x' axis, at
// centre distance i_c, the row centred on O' plus an offset; the tray turns
// about z by theta = theta0 + s (theta_end - theta0) (eq. 3.8), so container i
// (base centre r_i = r(s) + Rz(theta) d_i) moves as eqs. 2.41-2.43 say.
// Free rotation law (ThetaLaw::Free): theta(s) = sum_j Theta_j B_j(s), a clamped
// uniform cubic B-spline in s with Theta_0 = theta0, Theta_{m-1} = theta_end and
// the m - 2 interior control points unknowns appended to x. Rest to rest holds
// for any Theta (theta_dot = theta'(s) s_dot, theta_ddot = theta'' s_dot^2 +
// theta' s_ddot vanish with s_dot, s_ddot); Theta_j = theta0 + g_j (theta_end -
// theta0) at the Greville abscissae g_j is exactly the linear law (a B-spline
// reproduces linear functions), so the linear law is a feasible point.
//
// Unknowns x = [t_end, c_3 .. c_{n-4}]: the law s(tau) = sum_j c_j N_j(tau),
// tau = t/t_end, is a clamped uniform B-spline of degree 5 with n control
// points, c_0..c_2 = 0 and c_{n-3}..c_{n-1} = 1, so s(0) = 0, s(1) = 1 and
// ds, d2s vanish at both ends (rest to rest built in). The jerk is
// u = s'''(tau)/t_end^3 and the cost
//     J = t_end + k int_0^t_end u^2 dt = t_end + k c^T Q c / t_end^5,
// Q = int_0^1 N'''^T N''' dtau (exact Gauss quadrature).
//
// Constraints (all "g(x) <= 0", scaled to order one):
//   heights   eta_i(t_k)/eta_plan - 1 at every step k of the planning grid, for
//             each constrained container (sampled, not aggregated: the exact
//             sensitivities give every sample's gradient at no extra cost, and
//             AUGLAG/SLSQP handle a few thousand of them; a KS or p-norm
//             aggregate would either overestimate the peak or need a
//             continuation in its sharpness)
//   residual  eta_res,i/(f eta_plan) - 1: after t_end the tray is at rest and each
//             mode is a free damped oscillator; its largest later excursion is
//             bounded by the semi-major axis of the ellipse through the end state
//             (a = q, b = (dq + zeta w q)/w_d), which is what is constrained
//   jerk      +-s'''-control points/(u_max t_end^3) - 1 (the jerk B-spline lies in
//             the hull of its control points, so |u| <= u_max holds everywhere)
//   monotone  c_j - c_{j+1} <= 0 (s never runs backwards; also keeps s in [0, 1])
//   speed     sdot(t_k)/sdot_max(s(t_k)) - 1 at every grid step, if a limit is given
//
// Planning models: Lp (thesis eqs. 2.44/2.45: the linearised mode 1 in world
// axes, liquid not rotating, plus the forced-vortex term R^2 theta_dot^2/(4g))
// and Pmd (the nonlinear paraboloidal mass-damper of slosh_mode.h, N modes, in
// the container frame that turns with the tray; height = the PMSD map summed
// over modes, Table 1). Both are integrated by RK4 with t_end/M steps, and on
// Dual numbers for the gradients (planner_dual.hpp).
#pragma once


#include <limits>
#include <memory>
#include <vector>

#include "planner_path.hpp"
#include "slosh/slosh_params.h"

namespace slosh {
namespace planner {

struct LawGrid;

// The instruction set of the planner's gradient runs (PlanProblem::constraints with a
// gradient): the same operations in the same order on either, so the results are equal bit
// for bit; AVX2 takes four derivatives per instruction where the baseline takes two
// (planner_simulation.hpp). The default is AVX2 where the processor and the build have it.
enum class SimdKernel { Baseline, Avx2 };
const char *simd_kernel_name(SimdKernel k);
bool simd_kernel_available(SimdKernel k);
// Selects the kernel for every later gradient evaluation of the process, in any problem
// (std::invalid_argument if this processor or build lacks it); a test and benchmark switch,
// not a planning option.
void set_simd_kernel(SimdKernel k);
SimdKernel simd_kernel();

enum class PlanModel { Lp, Pmd };
enum class Constrain { All, Ec, IcEc };

const char *plan_model_name(PlanModel m);
const char *constrain_name(Constrain c);

enum class ThetaLaw { Linear, Free };

struct TraySpec {
    int n_containers = 1;
    double spacing = 0.15;  // i_c [m]
    double offset_x = 0, offset_y = 0;  // row centre relative to O', tray frame [m]
    double theta0 = 0, theta_end = 0;   // [rad]
    // Linear: theta linear in s, or, if theta_control is given, the cubic
    // B-spline theta(s) through those control points (all of them, the first
    // theta0, the last theta_end). Free: theta_points control points, the
    // interior ones unknowns, starting at theta_control (empty: the linear law).
    ThetaLaw theta_law = ThetaLaw::Linear;
    int theta_points = 6;  // 4..12
    std::vector<double> theta_control;  // [rad]
};

struct PlanSpec {
    Path path = Path::line(0.5, {1, 0, 0});
    slosh_container container{0.049, 0.08, SLOSH_WATER_DENSITY, SLOSH_WATER_KINEMATIC_VISCOSITY, 9.80665};
    TraySpec tray;
    PlanModel model = PlanModel::Lp;
    int pmd_modes = 3;
    // Lp: modes of the residual bound. 1 is the thesis' L_p; more adds modes
    // 2.. as linear oscillators (eq. 2.45 with their own omega, zeta) whose
    // PMSD-map heights (Table 1) count in the residual only, not in the heights
    // during the motion (plan() switches to 3 when the verifier's residual,
    // which holds modes 2 and 3, cannot be met otherwise).
    int lp_residual_modes = 1;
    double eta_max = 0.03;           // eta_lim [m]
    double residual_fraction = 0.2;  // residual limit / eta_lim
    Constrain constrain = Constrain::IcEc;
    double jerk_weight = 1e-3;  // k [s^6]
    double jerk_max = std::numeric_limits<double>::infinity();  // u_max [1/s^3]
    int law_points = 20;        // n control points of s(tau), 8..50
    // Optional path-speed limit sdot <= sdot_max(s) (e.g. the arm's joint speeds,
    // robot_constraint.hpp), linear between the samples; empty: none.
    std::vector<double> sdot_limit_s, sdot_limit;
};

// Container offsets d_i (tray frame) and which of them are constrained: IC is
// container 1 (most negative x'), EC container n_c (most positive x').
std::vector<double> container_offsets(const TraySpec &t);
std::vector<int> constrained_containers(const PlanSpec &spec);

// The law s(t) of a parameter vector and its time derivatives.
struct LawValue {
    double s = 0, ds = 0, dds = 0, ddds = 0;
};

// Tray and container kinematics at one instant.
struct TrayState {
    Vec3 r{}, v{}, a{};  // O'
    double theta = 0, dtheta = 0, ddtheta = 0;
};
struct ContainerState {
    Vec3 r{}, v{}, a{};  // base centre of a container
};

// A free path for the joint path and law problem (way-volumes): a clamped
// uniform B-spline of `degree` whose first and last control points stay where
// `control` puts them and whose interior ones are unknowns, appended to the
// law's: x = [t_end, law points, P_1x, P_1y, P_1z, ..., P_{n-2}z]. spec.path
// is then ignored.
struct FreePath {
    int degree = 3;
    std::vector<Vec3> control;  // all control points (the interior ones: the start of x)
};

class PlanProblem {
public:
    // eta_plan, residual_plan: the limits the planning model must respect [m]
    // (the user's, tightened after a failed verification); steps: grid M;
    // free_path: the path's interior control points are unknowns too (at most
    // 48 unknowns in all).
    PlanProblem(const PlanSpec &spec, double eta_plan, double residual_plan, int steps,
                const FreePath *free_path = nullptr);

    int n_params() const { return 1 + n_free_ + n_path_ + n_theta_; }
    int n_law_params() const { return 1 + n_free_; }
    int n_path_params() const { return n_path_; }
    // Free rotation law: the interior control points of theta(s), the last
    // n_theta_params() entries of x; 0 otherwise.
    int n_theta_params() const { return n_theta_; }
    int theta_index() const { return 1 + n_free_ + n_path_; }
    // All control points of theta(s) for x (from x with a free law, else the
    // fixed ones: given, or the linear law's); empty for the plain linear law.
    std::vector<double> theta_control(const double *x) const;
    // The path's control points of x (free path only).
    std::vector<Vec3> path_control(const double *x) const;
    int n_constraints() const;
    int steps() const { return M_; }
    int law_points() const { return n_ctrl_; }
    const PlanSpec &spec() const { return spec_; }
    const slosh_params &params() const { return params_; }

    // Cost and constraint vector (size n_constraints()); gradients if the
    // pointers are not null (grad_c row-major, n_constraints() x n_params()).
    double cost(const double *x, double *grad) const;
    void constraints(const double *x, double *c, double *grad_c) const;
    // Largest constraint value (no gradients).
    double max_constraint(const double *x) const;

    // c^T Q c = int_0^1 s_tautautau^2 dtau of x's law (needs jerk_weight > 0).
    double jerk_integral(const double *x) const;
    // The full control-point vector of x.
    std::vector<double> control_points(const double *x) const;
    // x for a given normalised law shape s(tau) (least squares, made monotone)
    // and duration.
    std::vector<double> fit(double (*shape)(double), double t_end) const;

    LawValue law(const double *x, double t) const;
    TrayState tray(const double *x, double t) const;  // theta from x if the rotation law is free
    // The tray for any law value, theta from the spec (TraySpec::theta_control,
    // else linear): for a free rotation law the starting one, not x's.
    TrayState tray_at(const LawValue &l) const;
    ContainerState container(const TrayState &tray, int i) const;

    // The planning model re-simulated on `steps` steps (e.g. 1 kHz): heights of
    // every container [i][k] at t_k = k t_end/steps, k = 0..steps, and the
    // residual bound of each.
    struct Dense {
        std::vector<std::vector<double>> eta;
        std::vector<double> residual;
    };
    Dense simulate(const double *x, int steps) const;

private:
    PlanSpec spec_;
    slosh_params params_;
    double eta_plan_, residual_plan_;
    int M_, n_ctrl_, n_free_, n_path_ = 0, n_theta_ = 0;
    std::vector<double> theta_knots_, theta_ctrl_;  // theta(s) spline (empty: linear)
    SplineBasisTable theta_basis_;
    FreePath free_path_;
    std::vector<double> path_knots_;
    SplineBasisTable path_basis_;  // the free path's basis
    std::vector<double> knots_;
    std::vector<double> offsets_;
    std::vector<int> constrained_;
    std::vector<std::vector<double>> Q_;   // jerk Gram matrix (n_ctrl x n_ctrl)
    std::vector<std::vector<double>> D3_;  // third-derivative control points (n_ctrl - 3 x n_ctrl)
    std::shared_ptr<const LawGrid> grid_;  // the law's basis on the planning grid

    // P: the path's control points (free path), else spec.path.
    template <class S, int K = 0>  // K: the kernel tag (planner_simulation.hpp)
    void run(const std::vector<S> &c, const S &T, int steps, const std::vector<int> &which,
             std::vector<std::vector<S>> *eta, std::vector<S> *residual,
             const std::vector<std::array<S, 3>> *P = nullptr, const std::vector<S> *Th = nullptr) const;
    TrayState tray_with(const LawValue &l, const std::vector<double> &theta_ctrl) const;
    template <int N, int K>
    void constraints_n(const double *x, double *c, double *grad_c) const;
    template <int K>
    void constraints_sized(const double *x, double *c, double *grad_c) const;
};

}  // namespace planner
}  // namespace slosh
