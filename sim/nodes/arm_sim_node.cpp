// arm_sim_node.cpp - the simulator node: lockstep clock, arm, plant, log (see header).
#include "arm_sim_node.hpp"

#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include "arm_sim.hpp"
#include "liquid_plant.hpp"
#include "msg_check.h"
#include "node_common.h"

namespace slosh::sim {

namespace {

constexpr double kConfigRepeat = 0.1;  // s between configuration messages in the handshake
constexpr double kBrakeSeconds = 3.0;  // simulated time the arm gets to stop when the controller is silent
constexpr double kAtRestSpeed = 1e-4;  // rad/s: every joint slower than this is at rest
constexpr int kMovingFlag = 1;         // SLOSH_CTRL_MOVING

int64_t utime_of(long tick, double dt) { return static_cast<int64_t>(std::llround(static_cast<double>(tick) * dt * 1e6)); }

void quat_of(const Eigen::Matrix3d &R, double q[4])
{
    Eigen::Quaterniond e(R);
    e.normalize();
    if (e.w() < 0) e.coeffs() *= -1;
    q[0] = e.w();
    q[1] = e.x();
    q[2] = e.y();
    q[3] = e.z();
}

Eigen::Matrix3d rotation_of(const double q[4])
{
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

void copy3(const Eigen::Vector3d &v, double out[3])
{
    for (int i = 0; i < 3; ++i) out[i] = v[i];
}

slosh_limits_t limits_msg(const slosh_limits &l) { return {l.vel, l.acc, l.jerk, l.snap}; }

// What the handlers collect between steps.
struct Inbox {
    int64_t run_id = 0;
    bool hello = false, ready = false, done = false, failed = false;
    int ctrl_status = 0;
    long long ctrl_ticks = 0, ctrl_rejected = 0, ctrl_setpoints_rejected = 0, ctrl_timeouts = 0;
    std::map<long, slosh_ctrl_output_t> outputs;  // by tick, for the step being waited for
    long want_first = 0, want_count = 0;
    long rejected = 0;
    lcm_t *log = nullptr;
};

void count_reject(Inbox *in, const char *channel, const char *why)
{
    ++in->rejected;
    std::fprintf(stderr, "slosh-arm-sim: %s message rejected: %s\n", channel, why);
}

void on_status(const lcm_recv_buf_t *, const char *channel, const slosh_node_status_t *m, void *user)
{
    Inbox *in = static_cast<Inbox *>(user);
    if (const char *why = slosh_msg_check_node_status(m)) return count_reject(in, channel, why);
    if (m->role != SLOSH_ROLE_CTRL) return;
    if (m->state == SLOSH_NODE_HELLO) {
        in->hello = true;
        return;
    }
    if (m->run_id != in->run_id) return;  // a node of another run
    in->ctrl_status = m->status;
    in->ctrl_ticks = m->ticks;
    in->ctrl_rejected = m->rejected;
    in->ctrl_setpoints_rejected = m->setpoints_rejected;
    in->ctrl_timeouts = m->timeouts;
    if (m->state == SLOSH_NODE_READY) in->ready = true;
    if (m->state == SLOSH_NODE_DONE) in->done = true;
    if (m->state == SLOSH_NODE_FAILED || m->state == SLOSH_NODE_LOST) in->failed = true;
}

void take_output(Inbox *in, const char *channel, const slosh_ctrl_output_t &m)
{
    if (m.tick < in->want_first || m.tick >= in->want_first + in->want_count)
        return count_reject(in, channel, "output for a tick not asked for");
    in->outputs[static_cast<long>(m.tick)] = m;
}

void on_output(const lcm_recv_buf_t *, const char *channel, const slosh_ctrl_output_t *m, void *user)
{
    Inbox *in = static_cast<Inbox *>(user);
    if (const char *why = slosh_msg_check_ctrl_output(m)) return count_reject(in, channel, why);
    take_output(in, channel, *m);
}

void on_batch(const lcm_recv_buf_t *, const char *channel, const slosh_ctrl_output_batch_t *m, void *user)
{
    Inbox *in = static_cast<Inbox *>(user);
    if (const char *why = slosh_msg_check_ctrl_output_batch(m)) return count_reject(in, channel, why);
    for (int i = 0; i < m->count; ++i) take_output(in, channel, m->out[i]);
}

slosh_ctrl_config_t config_msg(const SimScenario &s, int64_t run_id)
{
    const slosh_ctrl_config &c = s.ctrl;
    slosh_ctrl_config_t m;
    std::memset(&m, 0, sizeof m);
    m.run_id = run_id;
    m.dt = c.dt;
    m.container = {c.container.radius, c.container.fill_height, c.container.density, c.container.kinematic_viscosity,
                   c.container.gravity};
    for (int i = 0; i < 3; ++i) {
        m.workspace_min[i] = c.workspace_min[i];
        m.workspace_max[i] = c.workspace_max[i];
        m.initial_position[i] = c.initial_position[i];
    }
    m.gamma_max = c.gamma_max;
    m.tilt_max = c.tilt_max;
    m.zero_mode_periods = c.zero_mode_periods;
    m.lin_order = c.lin_order;
    m.centre_at_pendulum = static_cast<int8_t>(c.centre_at_pendulum);
    m.centre_height = c.centre_height;
    m.rim_height = c.rim_height;
    m.initial_gamma = c.initial_gamma;
    m.lin = limits_msg(c.lin);
    m.rot = limits_msg(c.rot);
    m.timeout_ticks = 100;
    m.n_containers = s.containers;
    const auto off = sim_container_offsets(s);
    for (int i = 0; i < s.containers; ++i)
        for (int j = 0; j < 3; ++j) m.container_offset[i][j] = off[static_cast<size_t>(i)][static_cast<size_t>(j)];
    return m;
}

slosh_setpoint_t setpoint_msg(const TimedSetpoint &t, double dt)
{
    slosh_setpoint_t m;
    std::memset(&m, 0, sizeof m);
    m.tick = t.tick;
    m.utime = utime_of(t.tick, dt);
    for (int i = 0; i < 3; ++i) m.target[i] = t.sp.target[i];
    m.gamma = t.sp.gamma;
    m.lin = limits_msg(t.sp.lin);
    m.rot = limits_msg(t.sp.rot);
    m.tilt = static_cast<int8_t>(t.sp.tilt);
    return m;
}

slosh_model_kind plant_model(const std::string &name)
{
    if (name == "pen") return SLOSH_MODEL_PEN;
    if (name == "pmd") return SLOSH_MODEL_PMD;
    return SLOSH_MODEL_PMSD;
}

// The controller's output at rest before the first tick (double core).
robot::Pose start_pose(const slosh_ctrl_config &cfg, std::string *why)
{
    auto c = std::make_unique<slosh_ctrl>();
    slosh_ctrl_output o;
    robot::Pose p;
    if (slosh_ctrl_init(c.get(), &cfg) != SLOSH_OK || slosh_ctrl_rest_output(c.get(), &o) != SLOSH_OK) {
        *why = "the controller configuration is refused by the double core";
        return p;
    }
    p.p = Eigen::Vector3d(o.position[0], o.position[1], o.position[2]);
    p.R = rotation_of(o.quat);
    return p;
}

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
    return v[i];
}

void sleep_until(double t)
{
    const double d = t - slosh_node_now();
    if (d <= 0) return;
    timespec ts;
    ts.tv_sec = static_cast<time_t>(d);
    ts.tv_nsec = static_cast<long>((d - static_cast<double>(ts.tv_sec)) * 1e9);
    nanosleep(&ts, nullptr);
}

// The simulation state of one run.
class Run {
public:
    Run(lcm_t *lcm, lcm_t *log, const SimScenario &s, const SimNodeOptions &o, const std::function<void()> &idle)
        : lcm_(lcm), log_(log), s_(s), opt_(o), idle_(idle), dt_(s.ctrl.dt)
    {
        in_.log = log;
    }

    ~Run()
    {
        if (sub_status_) slosh_node_status_t_unsubscribe(lcm_, sub_status_);
        if (sub_output_) slosh_ctrl_output_t_unsubscribe(lcm_, sub_output_);
        if (sub_batch_) slosh_ctrl_output_batch_t_unsubscribe(lcm_, sub_batch_);
    }
    Run(const Run &) = delete;
    Run &operator=(const Run &) = delete;

    SimReport go()
    {
        try {
            if (!setup() || !handshake()) return finish_report();
            loop();
        } catch (const std::exception &e) {
            fail(6, std::string("simulation error: ") + e.what());
        }
        return finish_report();
    }

private:
    lcm_t *lcm_, *log_;
    const SimScenario &s_;
    SimNodeOptions opt_;
    std::function<void()> idle_;
    double dt_;
    Inbox in_;
    SimReport r_;
    std::unique_ptr<ArmSim> arm_;
    std::unique_ptr<LiquidPlant> plant_;
    std::vector<double> latencies_;
    slosh_node_status_t_subscription_t *sub_status_ = nullptr;
    slosh_ctrl_output_t_subscription_t *sub_output_ = nullptr;
    slosh_ctrl_output_batch_t_subscription_t *sub_batch_ = nullptr;
    double sum_track2_ = 0;
    long track_n_ = 0;

    void fail(int code, const std::string &why)
    {
        if (r_.failure.empty()) {
            r_.failure = why;
            r_.exit_code = code;
        }
    }

    // Waits up to `seconds` of wall time for `done()`, handling messages.
    template <class Pred>
    bool wait_for(Pred done, double seconds)
    {
        const double end = slosh_node_now() + seconds;
        while (!done()) {
            const double left = end - slosh_node_now();
            if (left <= 0) return false;
            const int h = slosh_node_handle(lcm_, std::min(left, 0.002));
            if (h < 0) {
                fail(5, "connection to the LCM relay lost");
                return false;
            }
            if (idle_) idle_();
        }
        return true;
    }

    bool setup()
    {
        std::string why;
        const robot::Pose start = start_pose(s_.ctrl, &why);
        if (!why.empty()) {
            fail(3, why);
            return false;
        }
        const ArmSimConfig ac = arm_config(s_);
        cmd_pose_ = start;
        try {
            arm_ = std::make_unique<ArmSim>(robot::SmartSix::standard(), ac, start);
        } catch (const std::exception &e) {
            fail(6, std::string("the start pose: ") + e.what());
            return false;
        }
        PlantConfig pc;
        pc.container = s_.ctrl.container;
        pc.g = s_.ctrl.container.gravity;
        pc.model = plant_model(s_.plant_model);
        pc.modes = s_.plant_modes;
        pc.container_offsets.clear();
        for (const auto &o : sim_container_offsets(s_)) pc.container_offsets.emplace_back(o[0], o[1], o[2]);
        plant_ = std::make_unique<LiquidPlant>(pc);
        const PlantStatus ps = plant_->reset(tray_kinematics(arm_->last().tray, 0.0));
        if (ps != PlantStatus::Ok) {
            fail(6, std::string("plant reset: ") + plant_status_str(ps));
            return false;
        }
        r_.containers.resize(static_cast<size_t>(s_.containers));
        r_.min_position_margin.fill(1e300);
        r_.min_speed_margin.fill(1e300);
        sub_status_ = slosh_node_status_t_subscribe(lcm_, SLOSH_CH_STATUS, on_status, &in_);
        sub_output_ = slosh_ctrl_output_t_subscribe(lcm_, SLOSH_CH_OUTPUT, on_output, &in_);
        sub_batch_ = slosh_ctrl_output_batch_t_subscribe(lcm_, SLOSH_CH_OUTPUT_BATCH, on_batch, &in_);
        return true;
    }

    bool handshake()
    {
        if (!wait_for([&] { return in_.hello; }, opt_.start_timeout)) {
            fail(3, "no controller said hello within " + std::to_string(opt_.start_timeout) + " s");
            return false;
        }
        in_.run_id = 1;
        const slosh_ctrl_config_t cfg = config_msg(s_, in_.run_id);
        if (const char *why = slosh_msg_check_ctrl_config(&cfg)) {
            fail(3, std::string("configuration not sendable: ") + why);
            return false;
        }
        if (log_) slosh_ctrl_config_t_publish(log_, SLOSH_CH_CONFIG, &cfg);
        const double end = slosh_node_now() + opt_.start_timeout;
        while (!in_.ready && !in_.failed && slosh_node_now() < end) {
            slosh_ctrl_config_t_publish(lcm_, SLOSH_CH_CONFIG, &cfg);
            wait_for([&] { return in_.ready || in_.failed; }, kConfigRepeat);
            if (!r_.failure.empty()) return false;
        }
        if (!in_.ready) {
            fail(3, in_.failed ? "the controller refused the configuration (status " + std::to_string(in_.ctrl_status) + ")"
                               : "the controller did not confirm the configuration");
            return false;
        }
        return true;
    }

    // The states at tick k: to the log always, the arm state to the bus when `bus`.
    void publish_states(long k, bool bus = true)
    {
        const ArmTick &a = arm_->last();
        slosh_arm_state_t st;
        std::memset(&st, 0, sizeof st);
        st.tick = k;
        st.utime = utime_of(k, dt_);
        for (int j = 0; j < 6; ++j) {
            st.q[j] = a.actual.q[static_cast<size_t>(j)];
            st.qd[j] = a.actual.qd[static_cast<size_t>(j)];
            st.qdd[j] = a.actual.qdd[static_cast<size_t>(j)];
            const AxisFlags &f = a.actual.flags[static_cast<size_t>(j)];
            st.joint_flags[j] = (f.position_limit ? 1 : 0) | (f.velocity_saturated ? 2 : 0) |
                                (f.acceleration_saturated ? 4 : 0) | (a.cmd_speed_over[static_cast<size_t>(j)] ? 8 : 0);
        }
        copy3(a.tray.pose.p, st.tray_position);
        quat_of(a.tray.pose.R, st.tray_quat);
        copy3(a.tray.v, st.tray_velocity);
        copy3(a.tray.a, st.tray_acceleration);
        copy3(a.tray.w, st.tray_omega);
        copy3(a.tray.dw, st.tray_domega);
        st.tracking_error_m = a.position_error;
        st.tracking_error_rad = a.orientation_error;
        st.stopping = braking_ ? 1 : 0;
        if (bus) slosh_arm_state_t_publish(lcm_, SLOSH_CH_ARM_STATE, &st);
        if (!log_) return;
        slosh_arm_state_t_publish(log_, SLOSH_CH_ARM_STATE, &st);
        slosh_arm_joint_command_t jc;
        std::memset(&jc, 0, sizeof jc);
        jc.tick = k;
        jc.utime = st.utime;
        for (int j = 0; j < 6; ++j) {
            jc.q[j] = a.q_cmd[static_cast<size_t>(j)];
            jc.qd[j] = (a.q_cmd[static_cast<size_t>(j)] - prev_cmd_[static_cast<size_t>(j)]) / dt_;
        }
        copy3(cmd_pose_.p, jc.tray_position);
        quat_of(cmd_pose_.R, jc.tray_quat);
        jc.ik_status = static_cast<int32_t>(a.ik_status == robot::IkStatus::ok ? 0
                                            : a.ik_status == robot::IkStatus::unreachable ? 1
                                            : a.ik_status == robot::IkStatus::singular ? 2
                                            : a.ik_status == robot::IkStatus::joint_limit ? 3 : 1);
        slosh_arm_joint_command_t_publish(log_, SLOSH_CH_ARM_COMMAND, &jc);
        slosh_liquid_state_t ls;
        std::memset(&ls, 0, sizeof ls);
        ls.tick = k;
        ls.utime = st.utime;
        ls.n_containers = static_cast<int32_t>(plant_->containers());
        ls.n_modes = s_.plant_modes;
        for (size_t i = 0; i < plant_->containers(); ++i) {
            const ContainerLiquid &c = plant_->container(i);
            ls.eta[i] = c.eta;
            for (int m = 0; m < c.modes; ++m) {
                ls.eta_mode[i][m] = c.eta_mode[static_cast<size_t>(m)];
                const ModeState &q = c.state[static_cast<size_t>(m)];
                ls.mode_state[i][4 * m] = q.q0;
                ls.mode_state[i][4 * m + 1] = q.q1;
                ls.mode_state[i][4 * m + 2] = q.dq0;
                ls.mode_state[i][4 * m + 3] = q.dq1;
            }
            copy3(c.p, ls.container_position[i]);
            quat_of(c.R, ls.container_quat[i]);
        }
        for (size_t i = plant_->containers(); i < 8; ++i) ls.container_quat[i][0] = 1;
        slosh_liquid_state_t_publish(log_, SLOSH_CH_LIQUID, &ls);
    }

    bool braking_ = false;
    robot::Pose cmd_pose_ = robot::Pose();
    Joints prev_cmd_{};

    // One tick of the arm and the plant with the commanded tray pose.
    void advance(long k, const robot::Pose &cmd)
    {
        prev_cmd_ = arm_->last().q_cmd;
        cmd_pose_ = cmd;
        const ArmTick &a = arm_->step(cmd);
        const PlantStatus ps = plant_->advance(tray_kinematics(a.tray, static_cast<double>(k + 1) * dt_));
        if (ps != PlantStatus::Ok) throw std::runtime_error(std::string("plant at tick ") + std::to_string(k) + ": " + plant_status_str(ps));
        sum_track2_ += a.position_error * a.position_error;
        ++track_n_;
        r_.max_tracking_m = std::max(r_.max_tracking_m, a.position_error);
        r_.max_tracking_rad = std::max(r_.max_tracking_rad, a.orientation_error);
        const robot::LimitReport lim = arm_->arm().check_limits(a.actual.q, a.actual.qd);
        for (int j = 0; j < 6; ++j) {
            r_.min_position_margin[static_cast<size_t>(j)] = std::min(r_.min_position_margin[static_cast<size_t>(j)], lim.position_margin[static_cast<size_t>(j)]);
            r_.min_speed_margin[static_cast<size_t>(j)] = std::min(r_.min_speed_margin[static_cast<size_t>(j)], lim.speed_margin[static_cast<size_t>(j)]);
        }
    }

    void account(long k, const slosh_ctrl_output_t &o, bool resting)
    {
        const double t = static_cast<double>(k + 1) * dt_;
        for (size_t i = 0; i < plant_->containers(); ++i) {
            ContainerFigures &f = r_.containers[i];
            const double plant = plant_->container(i).eta;
            const double pred = i < static_cast<size_t>(o.n_containers) ? o.eta_predicted[i] : 0.0;
            if (resting) {
                f.plant_residual = std::max(f.plant_residual, plant);
                continue;
            }
            if (plant > f.plant_peak) {
                f.plant_peak = plant;
                f.plant_peak_t = t;
            }
            if (pred > f.predicted_peak) {
                f.predicted_peak = pred;
                f.predicted_peak_t = t;
            }
            f.max_difference = std::max(f.max_difference, std::fabs(plant - pred));
        }
    }

    void brake_arm(long k)
    {
        r_.controller_silent_tick = k;
        fail(4, "the controller stopped answering at tick " + std::to_string(k));
        std::fprintf(stderr, "slosh-arm-sim: %s: braking the arm\n", r_.failure.c_str());
        braking_ = true;
        const long n = static_cast<long>(kBrakeSeconds / dt_);
        for (long i = 0; i < n; ++i) {
            const ArmTick &a = arm_->last();
            double vmax = 0;
            for (double v : a.actual.qd) vmax = std::max(vmax, std::fabs(v));
            r_.arm_stop_max_speed = std::max(r_.arm_stop_max_speed, vmax);
            if (i > s_.servo_delay_ticks + 2 && vmax < kAtRestSpeed) break;
            const robot::Pose hold = cmd_pose_;  // the last command: the servo decelerates onto it
            advance(k + i, hold);
            ++r_.arm_stop_ticks;
            publish_states(k + i + 1);
        }
    }

    void loop()
    {
        const double wall0 = slosh_node_now();
        const long max_ticks = static_cast<long>(s_.max_seconds / dt_);
        const long rest_ticks = static_cast<long>(s_.rest_seconds / dt_);
        const long last_sp = s_.setpoints.empty() ? 0 : s_.setpoints.back().tick;
        size_t next_sp = 0;
        long k = 0, rest_since = -1;
        publish_states(0);
        while (k < max_ticks) {
            if (opt_.vanish_at_tick >= 0 && k >= opt_.vanish_at_tick) {
                fail(4, "stopped at tick " + std::to_string(k) + " (fault injection: simulator vanishes)");
                r_.ticks = k;
                r_.wall_seconds = slosh_node_now() - wall0;
                return;
            }
            if (opt_.freeze_ctrl_at_tick >= 0 && k >= opt_.freeze_ctrl_at_tick && opt_.ctrl_pid > 0) {
                ::kill(opt_.ctrl_pid, SIGSTOP);
                opt_.freeze_ctrl_at_tick = -1;
            }
            const long count = std::min<long>(s_.batch, max_ticks - k);
            if (s_.realtime) {
                const double due = wall0 + static_cast<double>(k) * dt_;
                if (slosh_node_now() > due + dt_) ++r_.deadline_misses;
                sleep_until(due);
            }
            while (next_sp < s_.setpoints.size() && s_.setpoints[next_sp].tick < k + count) {
                const slosh_setpoint_t m = setpoint_msg(s_.setpoints[next_sp++], dt_);
                slosh_setpoint_t_publish(lcm_, SLOSH_CH_SETPOINT, &m);
                if (log_) slosh_setpoint_t_publish(log_, SLOSH_CH_SETPOINT, &m);
            }
            slosh_step_t step{utime_of(k, dt_), k, in_.run_id, static_cast<int32_t>(count), 0};
            in_.outputs.clear();
            in_.want_first = k;
            in_.want_count = count;
            const double sent = slosh_node_now();
            slosh_step_t_publish(lcm_, SLOSH_CH_STEP, &step);
            if (log_) slosh_step_t_publish(log_, SLOSH_CH_STEP, &step);
            if (!wait_for([&] { return static_cast<long>(in_.outputs.size()) == count; }, s_.answer_timeout)) {
                r_.ticks = k;
                r_.wall_seconds = slosh_node_now() - wall0;
                if (r_.failure.empty()) brake_arm(k);
                return;
            }
            latencies_.push_back(slosh_node_now() - sent);
            for (long j = k; j < k + count; ++j) {
                const slosh_ctrl_output_t &o = in_.outputs.at(j);
                if (log_) slosh_ctrl_output_t_publish(log_, SLOSH_CH_OUTPUT, &o);
                robot::Pose cmd;
                cmd.p = Eigen::Vector3d(o.position[0], o.position[1], o.position[2]);
                cmd.R = rotation_of(o.quat);
                advance(j, cmd);
                const bool moving = (o.flags & kMovingFlag) != 0;
                if (j >= last_sp && !moving) {
                    if (rest_since < 0) {
                        rest_since = j;
                        r_.motion_end = static_cast<double>(j + 1) * dt_;
                    }
                } else {
                    rest_since = -1;
                }
                account(j, o, rest_since >= 0);
                if (j + 1 < k + count) publish_states(j + 1, false);
            }
            k += count;
            publish_states(k);
            if (rest_since >= 0 && k - rest_since >= rest_ticks) break;
        }
        r_.ticks = k;
        r_.wall_seconds = slosh_node_now() - wall0;
        if (k >= max_ticks) fail(6, "the controller did not come to rest within " + std::to_string(s_.max_seconds) + " s");
        slosh_step_t fin{utime_of(k, dt_), k, in_.run_id, 1, 1};
        slosh_step_t_publish(lcm_, SLOSH_CH_STEP, &fin);
        if (log_) slosh_step_t_publish(log_, SLOSH_CH_STEP, &fin);
        if (!wait_for([&] { return in_.done || in_.failed; }, s_.answer_timeout))
            fail(4, "the controller did not confirm the end of the run");
    }

    SimReport finish_report()
    {
        if (r_.wall_seconds > 0) r_.ticks_per_second = static_cast<double>(r_.ticks) / r_.wall_seconds;
        r_.round_trip.samples = static_cast<long>(latencies_.size());
        r_.round_trip.median = percentile(latencies_, 0.5);
        r_.round_trip.p99 = percentile(latencies_, 0.99);
        r_.round_trip.max = latencies_.empty() ? 0 : *std::max_element(latencies_.begin(), latencies_.end());
        r_.rms_tracking_m = track_n_ ? std::sqrt(sum_track2_ / static_cast<double>(track_n_)) : 0;
        if (arm_) {
            const ArmEvents &e = arm_->events();
            r_.first_unreachable = e.first_unreachable;
            r_.first_singular = e.first_singular;
            r_.first_joint_limit = e.first_joint_limit;
            r_.joint_limit_joint = e.joint_limit_joint;
            r_.first_speed_over = e.first_speed_over;
            r_.speed_over_joint = e.speed_over_joint;
            r_.speed_over_value = e.speed_over_value;
            r_.first_servo_saturation = e.first_servo_saturation;
            r_.ik_detail = e.first_detail;
        }
        r_.rejected_messages = in_.rejected;
        r_.ctrl_setpoints_rejected = in_.ctrl_setpoints_rejected;
        r_.ctrl_timeouts = in_.ctrl_timeouts;
        r_.ctrl_rejected = in_.ctrl_rejected;
        return r_;
    }
};

}  // namespace

ArmSimConfig arm_config(const SimScenario &s)
{
    ArmSimConfig ac = ArmSimConfig::defaults();
    ac.workspace_origin.p = Eigen::Vector3d(s.workspace_origin[0], s.workspace_origin[1], s.workspace_origin[2]);
    ac.servo.delay_ticks = s.servo_delay_ticks;
    ac.servo.dt = s.ctrl.dt;
    for (double &w : ac.servo.wn) w = 2 * M_PI * s.servo_bandwidth_hz;
    const robot::SmartSix arm = robot::SmartSix::standard();
    for (size_t j = 0; j < 6; ++j) ac.servo.amax[j] = arm.limits()[j].vmax / s.servo_accel_time;
    return ac;
}

TrayKinematics tray_kinematics(const robot::ToolMotion &m, double t)
{
    TrayKinematics k;
    k.t = t;
    k.p = m.pose.p;
    k.v = m.v;
    k.a = m.a;
    k.R = m.pose.R;
    k.w = m.w;
    k.dw = m.dw;
    return k;
}

SimReport run_arm_sim(lcm_t *lcm, lcm_t *log, const SimScenario &scenario, const SimNodeOptions &opt,
                      const std::function<void()> &idle)
{
    Run run(lcm, log, scenario, opt, idle);
    return run.go();
}

Json sim_report_json(const SimReport &r)
{
    auto num = [](double v, const char *key) { return json_number(v, key, 10); };
    Json containers = Json::array();
    for (size_t i = 0; i < r.containers.size(); ++i) {
        const ContainerFigures &c = r.containers[i];
        containers.push_back(Json{{"index", i + 1},
                                  {"plant_peak_m", num(c.plant_peak, "plant_peak_m")},
                                  {"plant_peak_t", num(c.plant_peak_t, "plant_peak_t")},
                                  {"predicted_peak_m", num(c.predicted_peak, "predicted_peak_m")},
                                  {"predicted_peak_t", num(c.predicted_peak_t, "predicted_peak_t")},
                                  {"peak_difference_m", num(c.predicted_peak - c.plant_peak, "peak_difference_m")},
                                  {"max_difference_m", num(c.max_difference, "max_difference_m")},
                                  {"plant_residual_m", num(c.plant_residual, "plant_residual_m")}});
    }
    Json pos = Json::array(), spd = Json::array();
    for (int j = 0; j < 6; ++j) {
        pos.push_back(num(r.min_position_margin[static_cast<size_t>(j)] > 1e299 ? 0 : r.min_position_margin[static_cast<size_t>(j)], "margin"));
        spd.push_back(num(r.min_speed_margin[static_cast<size_t>(j)] > 1e299 ? 0 : r.min_speed_margin[static_cast<size_t>(j)], "margin"));
    }
    return Json{{"ticks", r.ticks},
                {"wall_seconds", num(r.wall_seconds, "wall_seconds")},
                {"ticks_per_second", num(r.ticks_per_second, "ticks_per_second")},
                {"motion_end_s", num(r.motion_end, "motion_end_s")},
                {"round_trip_s", Json{{"median", num(r.round_trip.median, "median")},
                                      {"p99", num(r.round_trip.p99, "p99")},
                                      {"max", num(r.round_trip.max, "max")},
                                      {"samples", r.round_trip.samples}}},
                {"deadline_misses", r.deadline_misses},
                {"containers", containers},
                {"tracking", Json{{"max_position_m", num(r.max_tracking_m, "max_position_m")},
                                  {"rms_position_m", num(r.rms_tracking_m, "rms_position_m")},
                                  {"max_orientation_rad", num(r.max_tracking_rad, "max_orientation_rad")}}},
                {"joint_margins", Json{{"position_rad", pos}, {"speed_rad_s", spd}}},
                {"events", Json{{"first_unreachable_tick", r.first_unreachable},
                                {"first_singular_tick", r.first_singular},
                                {"first_joint_limit_tick", r.first_joint_limit},
                                {"joint_limit_joint", r.joint_limit_joint},
                                {"first_speed_over_tick", r.first_speed_over},
                                {"speed_over_joint", r.speed_over_joint},
                                {"speed_over_value_rad_s", num(r.speed_over_value, "speed_over_value")},
                                {"first_servo_saturation_tick", r.first_servo_saturation},
                                {"ik_detail", r.ik_detail},
                                {"controller_silent_tick", r.controller_silent_tick},
                                {"arm_stop_ticks", r.arm_stop_ticks},
                                {"arm_stop_max_speed_rad_s", num(r.arm_stop_max_speed, "arm_stop_max_speed")}}},
                {"messages_rejected", r.rejected_messages},
                {"controller", Json{{"setpoints_rejected", r.ctrl_setpoints_rejected},
                                    {"messages_rejected", r.ctrl_rejected},
                                    {"command_timeouts", r.ctrl_timeouts}}},
                {"failure", r.failure},
                {"exit_code", r.exit_code}};
}

}  // namespace slosh::sim
