// smart_six.hpp - Comau Smart-Six kinematics: forward kinematics of the tool
// frame with its velocities and accelerations, the geometric Jacobian, the
// closed-form inverse kinematics (spherical wrist) with branch selection, and
// the joint position and speed limits.
//
// Convention: standard (distal) Denavit-Hartenberg, frame i-1 -> i is
//   A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i),  theta_i = q_i + offset_i,
// base frame z up, x forward (the direction of the arm at q1 = 0). With
//   a = [0.15, 0.59, 0.13, 0, 0, 0] m, d = [0.45, 0, 0, 0.6471, 0, 0.095] m,
//   alpha = [-pi/2, 0, -pi/2, pi/2, -pi/2, 0], offset = [0, -pi/2, 0, 0, 0, 0]
// the joint angles q read as follows: q2 = 0 puts the upper arm vertical
// (positive q2 leans it forward), q3 = 0 puts the forearm at right angles to
// the upper arm (horizontal when q2 = 0; positive q3 lowers it), q5 = 0
// aligns the flange with the forearm. Home q = [0, 0, 0, 0, pi/2, 0] has the
// flange pointing straight down at (0.7971, 0, 1.075) m, away from every
// singularity (|sin q5| = 1, elbow |sin| = 0.98, wrist centre 0.80 m from axis 1).
// Every joint angle is positive about its DH z axis; the limits of
// DESIGN.md section 5 apply to q in this convention.
//
// Units: metres, radians, seconds. Poses map frame coordinates to the robot
// base frame: x_base = R x_frame + p.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace slosh::robot {

using Joints = std::array<double, 6>;

// Bad input to a function of this library or of the arm simulator (non-finite
// numbers, a non-orthonormal rotation, inconsistent parameters).
struct RobotInputError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

struct Pose {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

Pose compose(const Pose &a, const Pose &b);  // a * b
Pose inverse(const Pose &a);
// Rotation angle of a^T b (0...pi) and the distance |b.p - a.p|.
double orientation_error(const Pose &a, const Pose &b);
double position_error(const Pose &a, const Pose &b);
// Empty when the pose is finite and R is a proper rotation within tol
// (max |R^T R - I| and |det R - 1|); otherwise what is wrong.
std::string pose_problem(const Pose &pose, double tol = 1e-6);

// Tool-point motion in the base frame: pose, linear velocity and acceleration
// of the tool-frame origin, angular velocity and acceleration of the tool.
struct ToolMotion {
    Pose pose;
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
};

struct DhLink {
    double a, d, alpha, offset;
};

struct JointLimit {
    double lo, hi;  // position, rad
    double vmax;    // speed, rad/s (symmetric)
};

enum class IkStatus {
    ok,             // solution within the joint limits, away from singularities
    unreachable,    // wrist centre out of reach: reach_excess says by how much
    singular,       // solution found, but at a singularity (which: singularity)
    joint_limit,    // solution found, but joint limit_joint is beyond its limit by limit_excess
    invalid_input,  // non-finite or non-orthonormal target (detail)
};
const char *ik_status_name(IkStatus s);

enum class Singularity { none, wrist, elbow, shoulder };
const char *singularity_name(Singularity s);

// The eight closed-form branches. shoulder +1: theta1 = atan2(y_w, x_w) (the
// wrist centre in front of axis 1), -1: behind it. elbow +1: the home branch
// (elbow above the shoulder-wrist line), -1: below. wrist +1: sin q5 > 0.
struct IkBranch {
    int shoulder = 1, elbow = 1, wrist = 1;
};

struct IkResult {
    IkStatus status = IkStatus::invalid_input;
    Joints q{};
    IkBranch branch;
    // Conditioning figures, each 0 at its singularity:
    double wrist_sin = 0;      // |sin q5|
    double elbow_sin = 0;      // |sin| of the forearm angle to the upper arm line (0: stretched or folded)
    double shoulder_dist = 0;  // distance of the wrist centre from axis 1, m
    double reach_excess = 0;   // unreachable: metres beyond the outer (or inside the inner) reach
    Singularity singularity = Singularity::none;
    int limit_joint = -1;      // joint_limit: worst joint (0-based)
    double limit_excess = 0;   // rad beyond its limit
    std::string detail;
};

// Per-joint margins (rad, rad/s): positive inside, negative = violation.
struct LimitReport {
    std::array<double, 6> position_margin{};  // min(q - lo, hi - q)
    std::array<double, 6> speed_margin{};     // vmax - |qd|
    bool ok = true;                           // every margin >= 0 and every value finite
    int worst_position_joint = 0, worst_speed_joint = 0;
};

struct SingularTolerance {
    double wrist_sin = 1e-6, elbow_sin = 1e-6, shoulder_dist = 1e-6;
};

class SmartSix {
public:
    // The Comau Smart-Six of DESIGN.md section 5, tool = flange.
    static SmartSix standard();

    // Any arm of the same structure (d2 = d3 = d5 = 0, a4 = a5 = a6 = 0, the
    // alphas of the Smart-Six); throws RobotInputError otherwise.
    SmartSix(const std::array<DhLink, 6> &dh, const std::array<JointLimit, 6> &limits);

    void set_tool(const Pose &flange_to_tool);  // throws RobotInputError on a bad pose
    const Pose &tool() const { return tool_; }
    void set_singular_tolerance(const SingularTolerance &t) { sing_tol_ = t; }
    const std::array<DhLink, 6> &dh() const { return dh_; }
    const std::array<JointLimit, 6> &limits() const { return limits_; }
    static Joints home();

    Pose forward_flange(const Joints &q) const;
    Pose forward(const Joints &q) const;  // tool frame
    // Exact tool-point motion by the recursive (link-by-link) velocity and
    // acceleration propagation.
    ToolMotion forward_motion(const Joints &q, const Joints &qd, const Joints &qdd) const;
    // Geometric Jacobian of the tool point: [v; w] = J qd.
    Eigen::Matrix<double, 6, 6> jacobian(const Joints &q) const;

    // The branch nearest `near` (distance sum_i ((q_i - near_i)/vmax_i)^2, the
    // multiple of 2 pi of every joint chosen nearest near_i within its limits):
    // a trajectory solved tick by tick with near = the previous solution stays
    // on one branch and keeps joints 4 and 6 continuous (no wrap).
    IkResult inverse(const Pose &target, const Joints &near) const;
    // Every branch (up to 8; none when unreachable or invalid), each with its
    // own status, its 2 pi multiples chosen as in inverse().
    std::vector<IkResult> inverse_all(const Pose &target, const Joints &near) const;

    LimitReport check_limits(const Joints &q, const Joints &qd) const;

private:
    std::array<DhLink, 6> dh_;
    std::array<JointLimit, 6> limits_;
    Pose tool_;
    SingularTolerance sing_tol_;
    double link_L_, link_phi_;  // forearm: length and angle of (a3, d4) from the upper arm line

    void frames(const Joints &q, std::array<Pose, 7> &T) const;  // T[0] = base ... T[6] = flange
    double wrap_near(int joint, double x, double near) const;
    void classify(IkResult &r) const;
};

}  // namespace slosh::robot
