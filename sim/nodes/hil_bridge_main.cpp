// hil_bridge_main.cpp - slosh-hil-bridge: the controller's role towards
// slosh-arm-sim played by a board (the HIL image, firmware/mcu/hil_main.c)
// over a serial link, with faults injected on the host side of the link.
//
// LCM side: the controller handshake (HELLO until ctrl_config_t, READY), the
// setpoints of the simulator forwarded to the board as SETPOINT frames, and
// each step_t(k, count) answered with one ctrl_output_batch_t for plant ticks
// k .. k+count-1. The board keeps its own 1 kHz clock and sends an OUTPUT
// frame every 10th tick: plant tick k is board tick b0 + k (b0: the first
// OUTPUT after the first step), and the ticks between two frames are
// interpolated (cubic Hermite in position from the frames' velocities,
// linear in velocity, acceleration and rates, normalised linear quaternion).
// So the board's outputs pace the simulation.
//
// Link side, every 20 ms of wall time: a command (the pending SETPOINT, else a
// TICK as heartbeat) and a STATUS_REQUEST whose answer gives the round-trip
// time and the board's counters. After a command timeout (the board reports
// it) or a board reset, the bridge waits until the board is at rest and sends
// the setpoint in force again: the resume.
//
// Faults (--faults a,b,..., one after the other from --fault-start, each
// with the counter changes it must cause on the board):
//   corrupt      5 TICK frames with a CRC byte flipped   bad_crc (+truncated) +5, gaps +5
//   drop         5 TICK frames not sent                  gaps +5
//   duplicate    5 TICK frames sent twice                repeated +5
//   reorder      5 times a STATUS_REQUEST before its TICK gaps +5, out_of_order +5
//   delay        frames held for the outage, then sent   timeouts +1 (the board's timeout: 250 board ticks)
//   freeze       the bridge sends nothing for the outage timeouts +1
//   cut          the link closed for the outage, reopened timeouts +1
//   host-restart link closed, state dropped (sequence numbers from 0), reopened after the outage: timeouts +1
// An outage lasts kOutageTicks (400) of the board's ticks, and at least
// 600 ms (delay) or 700 ms of wall time: QEMU's instruction-counted clock can
// run behind the wall clock on a loaded host (0.55 of it at a load of 7 on
// two cores), and the board's 250 ms are its own. A frozen bridge reads the
// board's frames (and answers nothing) until the board's clock has passed
// them; a delay or a closed link cannot watch that clock, so they last the
// ticks at the board's tick rate of the last seconds, with a quarter margin.
//   board-reset  TEST_STALL: the board stops its loop, the watchdog restarts it: boots +1 (cause watchdog)
// cut, host-restart and board-reset lose board outputs: from then on the
// bridge leaves the simulator unanswered (it brakes the arm as for a silent
// controller) and drives the board alone until --ticks board ticks passed.
// At the end it writes --report (JSON): counters, faults and their checks,
// latency, tick rate, limit checks.
//
// --law-scenario FILE (a scenario.json of the built-in law, slosh hil
// --scenario law): the board plays its built-in law. The configuration the
// simulator must announce is the law's (law_ctrl_config of FILE's law.csv and
// container), as are the fixed-point scales. Right after the status probe a
// LAW_START with tick 0 re-initialises the board in it (slosh_hil_status.h);
// at the first OUTPUT at or after plant tick --law-tick, with the board at
// rest, a LAW_START names a board tick 30 ticks ahead, before which the law
// starts. Every OUTPUT from there is compared with the plan's row (the
// law's output of its start tick is law time dt, row 1; after the last row
// the plan rests there): rotation centre (the base centre: d = 0) and gamma
// within --plan-tolerance, the law flag on the plan's ticks.
//
// --law-source load: the law is loaded into the board first (a planned law
// that is not the image's built-in one): right after the probe the bridge
// sends the law and its configuration as a law image (slosh_law_image.h, or
// the fixed twin with the configuration and law designed here) in LAW_LOAD
// frames, two at a time, each pair followed by a status request whose
// answer it awaits (the board has taken the group), then LAW_LOAD_END, and
// waits for LAW_LOADED: a board that refuses the law is bad input (exit 2).
#include <lcm/lcm.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "atomic_file.hpp"
#include "json.hpp"
#include "law_source.hpp"
#include "law_table.hpp"
#include "line_scenario.hpp"
#include "motion_csv.hpp"
#include "msg_check.h"
#include "node_common.h"
#include "slosh/slosh_hil_status.h"
#include "slosh/slosh_law_image.h"
#include "slosh/slosh_law_image_q31.h"
#include "slosh/slosh_watchdog.h"
#include "slosh/slosh_link_codec.h"
#include "slosh/slosh_link_codec_q31.h"
#include "slosh/slosh_qdesign.h"
#include "sim_scenario.hpp"
#include "target_link.hpp"

using namespace slosh;

namespace {

constexpr long kOutputEvery = 10;      // board ticks per OUTPUT frame (hil_main.c)
constexpr double kSlot = 0.020;        // s between heartbeats / status requests
constexpr double kDt = 1e-3;
constexpr int kStreamEvents = 5;
constexpr double kDelayHold = 0.6;                   // s at least the delay fault holds every frame
constexpr double kOutageWall = 0.7;                  // s at least a freeze, cut or host-restart lasts
constexpr long kOutageTicks = 400;                   // board ticks every outage lasts: the board's timeout (250) and a margin
constexpr double kOutageMaxWall = 20;                // s a freeze waits for the board's clock at most
constexpr double kRateWindow = 3;                    // s of OUTPUT frames the board's tick rate is taken over
// LAW_LOAD frames sent before each status round trip: two (210 bytes), a few
// periods of the board's receive budget (96 bytes per period, hil_board.h;
// a board's UART at 921 600 baud brings 92 bytes per millisecond, QEMU's
// about 46).
constexpr int kLawLoadGroup = 2;
constexpr long kLawLead = 30;                        // board ticks between a LAW_START and the law's start

struct Sample {
    long tick = 0;  // board tick (this boot)
    slosh_ctrl_output o{};
};

struct Options {
    std::string url, port, build = "float", report;
    long baud = 921600, ticks = 60000, fault_start = 700;
    std::vector<std::string> faults;
    double start_timeout = 30;
    std::string law_scenario;  // empty: the line's configuration
    std::string law_source = "builtin";  // builtin (the image's own law) or load (sent over the link first)
    long law_tick = 100;
    double plan_tol = 1e-6;
};

std::string read_text(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError("cannot read " + path);
    std::string t((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return t;
}

struct FaultEvent {
    std::string name;
    long at = 0;      // plant-relative board tick
    int done = 0;     // events injected
    bool active = false, finished = false;
    // The bridge's stop, resume and boot counts when it began (-1: never began).
    long stops0 = -1, resumes0 = -1, boots0 = -1;
    // The board's tick, its timeouts and its bad frames (last STATUS) when it began.
    long board_tick0 = -1, timeouts0 = 0, bad0 = 0;
};

// A STATUS whose bad-frame counters (slosh_hil_frames_bad: CRC, oversized,
// type, truncated, repeated, out of order) rose since the boot's last one:
// where the bad frames came in and which fault (if any) was under way.
struct BadFrameEvent {
    uint32_t boot = 0;
    long tick = 0;
    long bad_crc = 0, truncated = 0, oversized = 0, bad_type = 0, repeated = 0, out_of_order = 0;
    std::string fault;
};

struct StatusTotals {
    std::map<uint32_t, slosh_hil_status> last_by_boot;  // the last STATUS of every boot
    slosh_hil_status sum() const
    {
        slosh_hil_status t{};
        for (const auto &[b, s] : last_by_boot) {
            t.frames += s.frames;
            t.bad_crc += s.bad_crc;
            t.oversized += s.oversized;
            t.bad_type += s.bad_type;
            t.truncated += s.truncated;
            t.repeated += s.repeated;
            t.out_of_order += s.out_of_order;
            t.gaps += s.gaps;
            t.rx_overrun += s.rx_overrun;
            t.tx_overrun += s.tx_overrun;
            t.deadline_overruns += s.deadline_overruns;
            t.missed_periods += s.missed_periods;
            t.late_start_overruns += s.late_start_overruns;
            t.worst_tick_cycles = std::max(t.worst_tick_cycles, s.worst_tick_cycles);
            t.timeouts += s.timeouts;
            t.rejected_setpoints += s.rejected_setpoints;
            t.bad_frames += s.bad_frames;
            t.tick += s.tick;
            t.boots = std::max(t.boots, s.boots);
            t.core_hz = s.core_hz;
        }
        return t;
    }
};

double percentile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
}

class Bridge {
public:
    explicit Bridge(const Options &o) : opt_(o)
    {
        cfg_ = line_scenario_config();
        fixed_ = o.build == "fixed";
        if (fixed_) cfg_q31_ = line_scenario_config_q31();
        if (!o.law_scenario.empty()) {
            law_ = true;
            const SimScenario ls = sim_scenario_from_json(parse_json(read_text(o.law_scenario), o.law_scenario), o.law_scenario);
            const LawTable t = law_table_from_csv(ls.law);
            cfg_ = law_ctrl_config(t, ls.ctrl.container);
            std::unique_ptr<LawQ31> q;
            if (fixed_) {
                q = design_law_q31(t, cfg_);
                cfg_q31_ = q->cfg;
            }
            if (o.law_source == "load") {
                uint32_t len = 0;
                slosh_status st;
                if (fixed_) {
                    law_image_.resize(slosh_law_q31_image_size(q->law.n_seg));
                    st = slosh_law_q31_put_image(&q->cfg, &q->law, law_image_.data(),
                                                 static_cast<uint32_t>(law_image_.size()), &len);
                } else {
                    const std::vector<slosh_law_knot> knots = law_knots(t);
                    const slosh_law law = law_view(t, knots);
                    law_image_.resize(slosh_law_image_size(law.n_seg));
                    st = slosh_law_put_image(&cfg_, &law, law_image_.data(), static_cast<uint32_t>(law_image_.size()), &len);
                }
                if (st != SLOSH_OK || len == 0) throw InputError(ls.law + ": the law does not fit a law image");
            } else if (o.law_source != "builtin") {
                throw InputError("--law-source must be builtin or load");
            }
            const CsvTable plan = parse_numeric_csv(read_text(ls.law), ls.law);
            const char *names[4] = {"x", "y", "z", "theta"};
            int c[4];
            for (int i = 0; i < 4; ++i)
                if ((c[i] = plan.column(names[i])) < 0) throw InputError(ls.law + ": no column " + names[i]);
            for (const std::vector<double> &r : plan.rows)
                plan_.push_back({r[static_cast<size_t>(c[0])], r[static_cast<size_t>(c[1])], r[static_cast<size_t>(c[2])],
                                 r[static_cast<size_t>(c[3])]});
            if (plan_.size() < 2) throw InputError(ls.law + ": fewer than two rows");
        }
        auto c = std::make_unique<slosh_ctrl>();
        if (slosh_ctrl_init(c.get(), &cfg_) != SLOSH_OK) throw std::runtime_error("the built-in configuration is refused");
        centre_d_ = c->centre_height;
        for (const std::string &f : o.faults) faults_.push_back({f, 0});
        long at = o.fault_start;
        for (FaultEvent &f : faults_) {
            f.at = at;
            at += 2500;
        }
    }

    ~Bridge()
    {
        if (lcm_ == nullptr) return;
        if (sub_config_) slosh_ctrl_config_t_unsubscribe(lcm_, sub_config_);
        if (sub_setpoint_) slosh_setpoint_t_unsubscribe(lcm_, sub_setpoint_);
        if (sub_step_) slosh_step_t_unsubscribe(lcm_, sub_step_);
        lcm_destroy(lcm_);
    }

    int run()
    {
        // The board first: a port with nothing on it, or a board speaking
        // another protocol, is refused before the simulation is involved.
        link_ = open_link(opt_.start_timeout);
        slosh_link_parser_init(&rx_);
        probe_board(opt_.start_timeout);
        if (!law_image_.empty()) load_law();
        if (law_) {  // the board in the law's configuration, before the simulation steps
            slosh_link_frame f;
            slosh_hil_put_law_start(0, &f);
            send(f);
        }
        lcm_ = slosh_node_lcm_create(opt_.url.c_str(), why_, sizeof why_);
        if (!lcm_) {
            std::fprintf(stderr, "slosh-hil-bridge: %s\n", why_);
            return 2;
        }
        sub_config_ = slosh_ctrl_config_t_subscribe(lcm_, SLOSH_CH_CONFIG, on_config, this);
        sub_setpoint_ = slosh_setpoint_t_subscribe(lcm_, SLOSH_CH_SETPOINT, on_setpoint, this);
        sub_step_ = slosh_step_t_subscribe(lcm_, SLOSH_CH_STEP, on_step, this);
        wall0_ = slosh_node_now();
        double next_slot = wall0_, next_hello = wall0_;
        while (!finished_) {
            const double now = slosh_node_now();
            if (run_id_ == 0 && now >= next_hello) {
                publish_status(SLOSH_NODE_HELLO);
                next_hello = now + 0.1;
                if (now - wall0_ > opt_.start_timeout) return fail("no configuration from the simulator");
            }
            if (now >= next_slot) {
                slot(now);
                next_slot += kSlot;
                if (next_slot < now) next_slot = now + kSlot;
            }
            flush_delayed(now);
            poll_once();
            answer_steps();
            if (detached_ && first_tick_ >= 0 && board_ticks() >= opt_.ticks + 200) finished_ = true;
            if (now - wall0_ > static_cast<double>(opt_.ticks) * kDt * 3 + 60) return fail("the run did not end in time");
        }
        // A last status of the current boot.
        for (int i = 0; i < 20 && !final_status(); ++i) {
            slot(slosh_node_now());
            const double end = slosh_node_now() + kSlot;
            while (slosh_node_now() < end) poll_once();
        }
        write_report();
        if (sim_finished_) publish_status(SLOSH_NODE_DONE);
        return 0;
    }

private:
    Options opt_;
    slosh_ctrl_config cfg_{};
    slosh_ctrl_q31_config cfg_q31_{};
    bool fixed_ = false, law_ = false;
    std::vector<uint8_t> law_image_;  // --law-source load: the image sent before the run
    Json law_load_ = Json::object();  // what loading it took
    long load_own_overruns_ = 0;      // the board's own overruns until the load ended (configuration, before the run)
    uint32_t load_boots_ = 0;         // the boot they were counted in
    double centre_d_ = 0;
    // The law: the plan's rows (x, y, z, theta), the board tick it starts before (-1: not yet asked).
    std::vector<std::array<double, 4>> plan_;
    long law_start_ = -1;
    uint32_t law_boot_ = 0;
    uint32_t law_boot_status_ = 0;  // the boot count the board reports for it
    long law_start_overruns_ = 0;   // on-time deadline overruns in the status window of the law's start
    long law_samples_ = 0, law_flag_samples_ = 0, plan_flag_samples_ = 0;
    double law_pos_err_ = 0, law_gamma_err_ = 0;
    lcm_t *lcm_ = nullptr;
    slosh_ctrl_config_t_subscription_t *sub_config_ = nullptr;
    slosh_setpoint_t_subscription_t *sub_setpoint_ = nullptr;
    slosh_step_t_subscription_t *sub_step_ = nullptr;
    char why_[256] = {0};
    std::unique_ptr<TargetLink> link_;
    slosh_link_parser rx_;
    uint16_t seq_ = 0;
    int64_t run_id_ = 0;
    double wall0_ = 0, last_rx_ = 0;
    bool finished_ = false, sim_finished_ = false, detached_ = false;
    std::string failure_;
    // Board outputs by plant-relative board tick.
    std::map<long, Sample> samples_;
    long b0_ = -1, first_tick_ = -1, last_tick_ = -1;
    uint32_t boot_ = 0;
    long ticks_prev_boots_ = 0;
    bool stepping_ = false;
    std::deque<slosh_step_t> steps_;
    long plant_ticks_ = 0;
    // Commands.
    bool have_sp_ = false, sp_pending_ = false;
    slosh_setpoint sp_{};
    uint32_t token_ = 0;
    std::map<uint32_t, double> requests_;
    static constexpr size_t kBadEventsKept = 200;
    std::vector<BadFrameEvent> bad_events_;  // the first kBadEventsKept
    long bad_events_seen_ = 0;
    int cut_waits_ = 0;  // slots the current cut waited for the board to read the link empty
    std::vector<double> rtt_;
    StatusTotals totals_;
    std::map<uint32_t, slosh_hil_timing> timing_by_boot_;  // the last TIMING of every boot
    std::deque<std::pair<double, long>> clock_;           // (wall s, board ticks) of the recent OUTPUT frames
    bool frozen_ = false;                                  // within a freeze fault: the board is heard, not answered
    uint32_t timeouts_seen_ = 0;
    bool resume_wait_ = false;
    long resumes_ = 0, stops_ = 0, stops_at_rest_ = 0;
    bool moving_ = false;
    // Faults.
    std::vector<FaultEvent> faults_;
    std::vector<std::pair<double, std::vector<uint8_t>>> delayed_;
    double delay_until_ = -1;
    long slot_count_ = 0;
    // Checks.
    long samples_checked_ = 0, limit_violations_ = 0, non_finite_ = 0, missing_outputs_ = 0;
    double max_vc_ = 0, max_ac_ = 0, max_tilt_ = 0;
    std::string first_violation_;
    double last_board_rx_wall_ = 0, first_board_rx_wall_ = -1;
    long board_frames_rx_ = 0;

    int fail(const std::string &why)
    {
        failure_ = why;
        std::fprintf(stderr, "slosh-hil-bridge: %s\n", why.c_str());
        write_report();
        return 1;
    }

    std::unique_ptr<TargetLink> open_link(double timeout)
    {
        if (opt_.port.rfind("tcp:", 0) == 0) return open_tcp_link(std::stoi(opt_.port.substr(4)), timeout);
        return open_serial_link(opt_.port, opt_.baud);
    }

    // Status requests until the board answers one in this bridge's protocol
    // version; InputError (exit 2) for another version or for silence.
    void probe_board(double timeout)
    {
        const double start = slosh_node_now();
        while (slosh_node_now() - start < timeout) {
            slosh_link_frame req;
            slosh_hil_put_request(++token_, &req);
            try {
                send(req);
            } catch (const std::exception &e) {  // a port that takes no bytes is bad input too
                throw InputError("cannot write a status request to " + opt_.port + ": " + e.what());
            }
            slosh_link_frame f;
            const bool answered = await_frame(std::min(0.05, timeout), [&](const slosh_link_frame &g) {
                f = g;
                return g.type == SLOSH_LINK_STATUS;
            });
            if (answered) {
                const uint32_t version = slosh_hil_status_protocol(&f);
                if (version != SLOSH_HIL_PROTOCOL)
                    throw InputError("the board on " + opt_.port + " speaks HIL protocol version " + std::to_string(version) +
                                     "; this bridge speaks version " + std::to_string(SLOSH_HIL_PROTOCOL) +
                                     " (load the HIL image built with this host: slosh_hil.elf or slosh_hil_q31.elf)");
                slosh_hil_status st;
                if (slosh_hil_get_status(&f, &st) != SLOSH_OK)
                    throw InputError("the board on " + opt_.port + " sent a STATUS frame of " + std::to_string(f.len) +
                                     " bytes, not the " + std::to_string(SLOSH_HIL_STATUS_SIZE) + " of protocol version " +
                                     std::to_string(SLOSH_HIL_PROTOCOL));
                return;
            }
        }
        char secs[32];
        std::snprintf(secs, sizeof secs, "%g s", timeout);
        throw InputError("nothing on " + opt_.port + " answered a status request within " + secs +
                         " (no HIL board there, or another baud rate?)");
    }

    // Reads the link until `done` says so for a frame or `timeout` passed (false then).
    template <class Done>
    bool await_frame(double timeout, Done done)
    {
        const double start = slosh_node_now();
        while (slosh_node_now() - start < timeout) {
            pollfd p{link_->read_fd(), POLLIN, 0};
            if (::poll(&p, 1, 5) <= 0) continue;
            uint8_t buf[512];
            const size_t n = link_->read_some(buf, sizeof buf);
            for (size_t i = 0; i < n; ++i) slosh_link_parser_push(&rx_, buf[i]);
            slosh_link_frame f;
            while (slosh_link_parser_next(&rx_, &f))
                if (done(f)) return true;
        }
        return false;
    }

    void send(slosh_link_frame &f)
    {
        f.seq = seq_++;
        std::vector<uint8_t> out;
        put(f, out);
        link_->write_all(out.data(), out.size(), 1.0);
    }

    // The law image into the board (--law-source load), before the simulation.
    void load_law()
    {
        const double t0 = slosh_node_now();
        const uint32_t size = static_cast<uint32_t>(law_image_.size());
        uint32_t off = 0;
        int frames = 0;
        while (off < size) {
            for (int g = 0; g < kLawLoadGroup && off < size; ++g) {
                const uint32_t n = std::min<uint32_t>(SLOSH_HIL_LAW_LOAD_CHUNK, size - off);
                slosh_link_frame f;
                slosh_hil_put_law_load(off, law_image_.data() + off, n, &f);
                send(f);
                off += n;
                ++frames;
            }
            slosh_link_frame req;
            const uint32_t token = ++token_;
            slosh_hil_put_request(token, &req);
            send(req);
            const bool answered = await_frame(2.0, [&](const slosh_link_frame &f) {
                slosh_hil_status st;
                return f.type == SLOSH_LINK_STATUS && slosh_hil_get_status(&f, &st) == SLOSH_OK && st.token == token;
            });
            if (!answered) throw std::runtime_error("the board stopped answering while the law was loaded");
        }
        slosh_link_frame end;
        slosh_hil_put_law_load_end(size, &end);
        send(end);
        slosh_status result = SLOSH_E_STATE;
        uint32_t n_seg = 0;
        const bool loaded = await_frame(5.0, [&](const slosh_link_frame &f) {
            return f.type == SLOSH_LINK_LAW_LOADED && slosh_hil_get_law_loaded(&f, &result, &n_seg) == SLOSH_OK;
        });
        if (!loaded) throw std::runtime_error("the board did not report the loaded law within 5 s");
        // The board's counters at the end of the load: loading is a configuration step before the run
        // (the board at rest, no plant yet), and its own overruns are reported apart from the run's.
        slosh_link_frame req;
        const uint32_t token = ++token_;
        slosh_hil_put_request(token, &req);
        send(req);
        slosh_hil_status after{};
        const bool counted = await_frame(2.0, [&](const slosh_link_frame &f) {
            return f.type == SLOSH_LINK_STATUS && slosh_hil_get_status(&f, &after) == SLOSH_OK && after.token == token;
        });
        if (!counted) throw std::runtime_error("the board stopped answering after the law was loaded");
        load_own_overruns_ = static_cast<long>(after.deadline_overruns) - static_cast<long>(after.late_start_overruns);
        load_boots_ = after.boots;
        if (result != SLOSH_OK)
            throw InputError("the board refused the law (" + std::string(slosh_status_str(result)) + "): " +
                             std::to_string(size) + " bytes; the HIL image holds a law image of at most 24 576 bytes, "
                             "about 370 knots, with a configuration it accepts");
        law_load_ = Json{{"bytes", size}, {"frames", frames}, {"segments", n_seg}, {"own_overruns", load_own_overruns_},
                         {"seconds", json_number(slosh_node_now() - t0, "seconds", 4)}};
        std::fprintf(stderr, "slosh-hil-bridge: law loaded: %u bytes in %d frames, %u segments checked, %.3f s\n", size,
                     frames, n_seg, slosh_node_now() - t0);
    }

    long board_ticks() const { return ticks_prev_boots_ + (last_tick_ >= 0 ? last_tick_ : 0); }

    void publish_status(int state)
    {
        slosh_node_status_t s;
        std::memset(&s, 0, sizeof s);
        s.utime = static_cast<int64_t>(plant_ticks_) * 1000;
        s.run_id = run_id_;
        s.role = SLOSH_ROLE_CTRL;
        s.build = fixed_ ? SLOSH_BUILD_FIXED : SLOSH_BUILD_FLOAT;
        s.state = static_cast<int8_t>(state);
        s.ticks = plant_ticks_;
        const slosh_hil_status t = totals_.sum();
        s.setpoints_rejected = t.rejected_setpoints;
        s.timeouts = t.timeouts;
        slosh_node_status_t_publish(lcm_, SLOSH_CH_STATUS, &s);
    }

    static void on_config(const lcm_recv_buf_t *, const char *, const slosh_ctrl_config_t *m, void *u)
    {
        Bridge *b = static_cast<Bridge *>(u);
        if (slosh_msg_check_ctrl_config(m) != nullptr || b->run_id_ != 0) {
            if (b->run_id_ != 0 && m->run_id == b->run_id_) b->publish_status(SLOSH_NODE_READY);
            return;
        }
        // The board carries its configuration built in: the simulator's must be it.
        bool same = std::fabs(m->dt - b->cfg_.dt) < 1e-12 &&
                    std::fabs(m->container.radius - b->cfg_.container.radius) < 1e-12 &&
                    std::fabs(m->initial_position[0] - b->cfg_.initial_position[0]) < 1e-12;
        if (b->law_) {  // the law's: every member the law's configuration sets
            const slosh_ctrl_config &c = b->cfg_;
            auto near = [](double x, double y) { return std::fabs(x - y) <= 1e-12 * std::max(1.0, std::fabs(y)); };
            same = same && near(m->container.fill_height, c.container.fill_height) && near(m->gamma_max, c.gamma_max) &&
                   near(m->initial_gamma, c.initial_gamma) && near(m->centre_height, c.centre_height) &&
                   m->centre_at_pendulum == c.centre_at_pendulum && m->zero_mode_periods == c.zero_mode_periods &&
                   m->lin_order == c.lin_order && near(m->lin.vel, c.lin.vel) && near(m->lin.acc, c.lin.acc) &&
                   near(m->lin.jerk, c.lin.jerk) && near(m->rot.vel, c.rot.vel) && near(m->rot.acc, c.rot.acc) &&
                   near(m->rot.jerk, c.rot.jerk);
            for (int i = 0; i < 3; ++i)
                same = same && near(m->initial_position[i], c.initial_position[i]) && near(m->workspace_min[i], c.workspace_min[i]) &&
                       near(m->workspace_max[i], c.workspace_max[i]);
        }
        b->run_id_ = m->run_id;
        b->publish_status(same ? SLOSH_NODE_READY : SLOSH_NODE_FAILED);
        if (!same) b->failure_ = "the simulator's configuration is not the board's built-in one";
    }

    static void on_setpoint(const lcm_recv_buf_t *, const char *, const slosh_setpoint_t *m, void *u)
    {
        Bridge *b = static_cast<Bridge *>(u);
        if (slosh_msg_check_setpoint(m) != nullptr) return;
        slosh_setpoint sp{};
        for (int i = 0; i < 3; ++i) sp.target[i] = m->target[i];
        sp.gamma = m->gamma;
        sp.lin = {m->lin.vel, m->lin.acc, m->lin.jerk, m->lin.snap};
        sp.rot = {m->rot.vel, m->rot.acc, m->rot.jerk, m->rot.snap};
        sp.tilt = m->tilt;
        b->sp_ = sp;
        b->have_sp_ = true;
        b->sp_pending_ = true;
        b->resume_wait_ = false;
        b->send_command(slosh_node_now());  // at once, not at the next slot
    }

    static void on_step(const lcm_recv_buf_t *, const char *, const slosh_step_t *m, void *u)
    {
        Bridge *b = static_cast<Bridge *>(u);
        if (slosh_msg_check_step(m) != nullptr || m->run_id != b->run_id_) return;
        if (m->finish) {
            b->sim_finished_ = true;
            b->finished_ = true;
            return;
        }
        b->stepping_ = true;
        b->steps_.push_back(*m);
    }

    // ---- link output ----
    void put(const slosh_link_frame &f, std::vector<uint8_t> &out)
    {
        uint8_t bytes[SLOSH_LINK_MAX_FRAME];
        const size_t n = slosh_link_encode(&f, bytes, sizeof bytes);
        out.insert(out.end(), bytes, bytes + n);
    }

    slosh_link_frame command_frame()
    {
        slosh_link_frame f;
        std::memset(&f, 0, sizeof f);
        if (sp_pending_) {
            if (fixed_) {
                const slosh_setpoint_q31 q = to_setpoint_q31(sp_, cfg_q31_);
                slosh_link_q31_put_setpoint(&q, &f);
            } else {
                slosh_link_put_setpoint(&sp_, &f);
            }
            sp_pending_ = false;
        } else {
            f.type = SLOSH_LINK_TICK;
            f.len = 0;
        }
        f.seq = seq_++;
        return f;
    }

    void send_bytes(const std::vector<uint8_t> &bytes, double now)
    {
        if (bytes.empty()) return;
        if (now < delay_until_ || !delayed_.empty()) {  // behind the held frames, never before them
            delayed_.push_back({now, bytes});
            flush_delayed(now);
            return;
        }
        if (!link_ || !link_->is_open()) return;
        try {
            link_->write_all(bytes.data(), bytes.size(), 1.0);
        } catch (const std::exception &e) {
            std::fprintf(stderr, "slosh-hil-bridge: %s\n", e.what());
        }
    }

    void flush_delayed(double now)
    {
        if (delayed_.empty() || now < delay_until_) return;
        std::vector<std::pair<double, std::vector<uint8_t>>> held;
        held.swap(delayed_);
        for (auto &d : held)
            if (link_ && link_->is_open()) link_->write_all(d.second.data(), d.second.size(), 1.0);
    }

    void send_command(double now)
    {
        std::vector<uint8_t> out;
        put(command_frame(), out);
        send_bytes(out, now);
    }

    FaultEvent *current_fault()
    {
        if (first_tick_ < 0 || b0_ < 0) return nullptr;
        const long t = board_ticks() - b0_;
        for (FaultEvent &f : faults_)
            if (!f.finished && t >= f.at) return &f;
        return nullptr;
    }

    // One 20 ms slot: command + status request, with the fault of the moment.
    void slot(double now)
    {
        ++slot_count_;
        FaultEvent *f = current_fault();
        if (f && !f->active) {
            f->active = true;
            f->stops0 = stops_;
            f->resumes0 = resumes_;
            f->boots0 = static_cast<long>(totals_.last_by_boot.size());
            f->board_tick0 = board_ticks();
            const slosh_hil_status t = totals_.sum();
            f->timeouts0 = t.timeouts;
            f->bad0 = slosh_hil_frames_bad(&t);
            cut_waits_ = 0;
            std::fprintf(stderr, "slosh-hil-bridge: fault %s at board tick %ld\n", f->name.c_str(), board_ticks());
        }
        if (f && (f->name == "cut" || f->name == "host-restart")) {
            // The link goes down between frames: once the board has answered
            // the last status request (the last frame sent) it has read every
            // byte, so the cut truncates nothing. A link that closes while a
            // frame is still queued (QEMU drops what its UART has not taken)
            // would add one truncated frame to the board's counters. Waiting
            // is bounded (an answer lost to an earlier fault must not hold
            // the cut back for ever).
            if (requests_.count(token_) && ++cut_waits_ < 10) return;
            timing_fault(*f, now);
            return;
        }
        slosh_link_frame cmd = command_frame();
        slosh_link_frame req;
        slosh_hil_put_request(++token_, &req);
        req.seq = seq_++;
        std::vector<uint8_t> a, b;
        put(cmd, a);
        put(req, b);
        const bool stream = f && (f->name == "corrupt" || f->name == "drop" || f->name == "duplicate" || f->name == "reorder");
        const bool event = stream && cmd.type == SLOSH_LINK_TICK && slot_count_ % 3 == 0;
        if (event) {
            if (f->name == "corrupt") {
                a[6] ^= 0x01;  // the CRC's low byte: the frame fails its CRC and nothing else
                if (a[6] == SLOSH_LINK_SYNC0) a[6] ^= 0x03;
            }
            std::vector<uint8_t> out;
            auto add = [&out](const std::vector<uint8_t> &x) { out.insert(out.end(), x.begin(), x.end()); };
            if (f->name == "corrupt") add(a), add(b);
            if (f->name == "duplicate") add(a), add(a), add(b);
            if (f->name == "drop") add(b);
            if (f->name == "reorder") add(b), add(a);
            requests_[token_] = now;
            send_bytes(out, now);
            if (++f->done >= kStreamEvents) f->finished = true;
            return;
        }
        requests_[token_] = now;
        std::vector<uint8_t> out = a;
        out.insert(out.end(), b.begin(), b.end());
        send_bytes(out, now);
        if (f && !stream) timing_fault(*f, now);
    }

    void timing_fault(FaultEvent &f, double now)
    {
        f.done = 1;
        f.finished = true;
        if (f.name == "delay") {
            delay_until_ = now + std::max(kDelayHold, outage_at_board_rate());
        } else if (f.name == "freeze") {
            freeze(now);
        } else if (f.name == "cut" || f.name == "host-restart") {
            detach("link " + f.name);
            link_->close();
            std::this_thread::sleep_for(std::chrono::duration<double>(std::max(kOutageWall, outage_at_board_rate())));
            if (f.name == "host-restart") {
                seq_ = 0;
                slosh_link_parser_init(&rx_);
                requests_.clear();
                delayed_.clear();
                sp_pending_ = have_sp_;  // the restarted host sends its setpoint again
            }
            link_->open(5.0);
        } else if (f.name == "board-reset") {
            detach("board reset");
            slosh_link_frame s;
            std::memset(&s, 0, sizeof s);
            s.type = SLOSH_LINK_TEST_STALL;
            s.seq = seq_++;
            std::vector<uint8_t> out;
            put(s, out);
            send_bytes(out, now);
        }
    }

    // The board's ticks per wall second over the last kRateWindow seconds (1 kHz before there are two frames).
    double board_rate() const
    {
        if (clock_.size() < 2) return 1000.0;
        const double dw = clock_.back().first - clock_.front().first;
        const double dt = static_cast<double>(clock_.back().second - clock_.front().second);
        if (dw < 0.1 || dt <= 0) return 1000.0;
        return dt / dw;
    }

    // Wall seconds for kOutageTicks of the board at its recent rate, a quarter more for its changes.
    double outage_at_board_rate() const { return 1.25 * static_cast<double>(kOutageTicks) / std::min(board_rate(), 1000.0); }

    // A frozen host: nothing sent, nothing answered, until the board's clock
    // (read from its OUTPUT frames) has run kOutageTicks and kOutageWall passed.
    void freeze(double now)
    {
        frozen_ = true;
        const long t0 = board_ticks();
        for (;;) {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            if (link_ && link_->is_open()) read_link();
            const double waited = slosh_node_now() - now;
            if (board_ticks() - t0 >= kOutageTicks && waited >= kOutageWall) break;
            if (waited >= kOutageMaxWall) {
                std::fprintf(stderr, "slosh-hil-bridge: freeze: the board's clock ran %ld ticks in %.0f s\n", board_ticks() - t0, waited);
                break;
            }
        }
        frozen_ = false;
    }

    void detach(const std::string &why)
    {
        if (detached_) return;
        detached_ = true;
        std::fprintf(stderr, "slosh-hil-bridge: %s: the simulator is no longer answered (plant tick %ld)\n", why.c_str(), plant_ticks_);
    }

    // ---- link input ----
    void poll_once()
    {
        pollfd p[2];
        int n = 0;
        const int lfd = lcm_get_fileno(lcm_);
        if (lfd >= 0) p[n++] = {lfd, POLLIN, 0};
        const int tfd = link_ && link_->is_open() ? link_->read_fd() : -1;
        if (tfd >= 0) p[n++] = {tfd, POLLIN, 0};
        ::poll(p, static_cast<nfds_t>(n), 1);
        if (lfd >= 0 && (p[0].revents & POLLIN)) {
            if (slosh_node_handle(lcm_, 0) < 0) {
                finished_ = true;
                failure_ = "connection to the LCM relay lost";
            }
        }
        if (tfd >= 0) read_link();
    }

    void read_link()
    {
        uint8_t buf[4096];
        for (;;) {
            size_t n = 0;
            try {
                n = link_->read_some(buf, sizeof buf);
            } catch (const std::exception &e) {
                link_->close();
                std::fprintf(stderr, "slosh-hil-bridge: %s; reopening\n", e.what());
                try {
                    link_->open(2.0);
                } catch (const std::exception &) {
                }
                return;
            }
            if (n == 0) return;
            const double now = slosh_node_now();
            if (now - last_rx_ > 0.02) rx_.have_seq = 0;  // after silence: the board may have restarted
            last_rx_ = now;
            for (size_t i = 0; i < n; ++i) slosh_link_parser_push(&rx_, buf[i]);
            slosh_link_frame f;
            while (slosh_link_parser_next(&rx_, &f)) take_frame(f, now);
        }
    }

    bool decode(const slosh_link_frame &f, Sample &s)
    {
        uint32_t tick = 0;
        if (fixed_) {
            slosh_ctrl_q31_output q;
            if (slosh_link_q31_get_output(&f, &q, &tick) != SLOSH_OK) return false;
            slosh_qdesign_output_to_real(&cfg_q31_, &q, &s.o);
        } else {
            if (slosh_link_get_output(&f, &s.o, &tick) != SLOSH_OK) return false;
        }
        s.tick = static_cast<long>(tick);
        return true;
    }

    void note_bad_frames(const slosh_hil_status &st)
    {
        const auto prev = totals_.last_by_boot.find(st.boots);
        slosh_hil_status p{};
        if (prev != totals_.last_by_boot.end()) p = prev->second;
        if (slosh_hil_frames_bad(&st) <= slosh_hil_frames_bad(&p)) return;
        ++bad_events_seen_;
        if (bad_events_.size() >= kBadEventsKept) return;
        BadFrameEvent e;
        e.boot = st.boots;
        e.tick = static_cast<long>(st.tick);
        e.bad_crc = static_cast<long>(st.bad_crc) - static_cast<long>(p.bad_crc);
        e.truncated = static_cast<long>(st.truncated) - static_cast<long>(p.truncated);
        e.oversized = static_cast<long>(st.oversized) - static_cast<long>(p.oversized);
        e.bad_type = static_cast<long>(st.bad_type) - static_cast<long>(p.bad_type);
        e.repeated = static_cast<long>(st.repeated) - static_cast<long>(p.repeated);
        e.out_of_order = static_cast<long>(st.out_of_order) - static_cast<long>(p.out_of_order);
        for (const FaultEvent &f : faults_)
            if (f.active && !f.finished) e.fault = f.name;
        if (e.fault.empty())  // the last fault that began, if one has
            for (const FaultEvent &f : faults_)
                if (f.stops0 >= 0) e.fault = f.name + " (last begun)";
        bad_events_.push_back(e);
    }

    void take_frame(const slosh_link_frame &f, double now)
    {
        if (f.type == SLOSH_LINK_STATUS) {
            slosh_hil_status st;
            if (slosh_hil_get_status(&f, &st) != SLOSH_OK) return;
            auto it = requests_.find(st.token);
            if (it != requests_.end()) {
                rtt_.push_back(now - it->second);
                requests_.erase(requests_.begin(), std::next(it));
            }
            if (law_ && law_start_ >= 0 && st.boots == law_boot_status_) {
                // On-time overruns in the status window that holds the law's start tick.
                const auto prev = totals_.last_by_boot.find(st.boots);
                if (prev != totals_.last_by_boot.end() && static_cast<long>(prev->second.tick) <= law_start_ + 1 &&
                    static_cast<long>(st.tick) > law_start_) {
                    const auto on_time = [](const slosh_hil_status &x) { return static_cast<long>(x.deadline_overruns) - x.late_start_overruns; };
                    law_start_overruns_ += on_time(st) - on_time(prev->second);
                }
            }
            note_bad_frames(st);
            totals_.last_by_boot[st.boots] = st;
            if (st.timeouts != timeouts_seen_ && st.boots == boot_) {
                timeouts_seen_ = st.timeouts;
                resume_wait_ = have_sp_;
                ++stops_;
            }
            return;
        }
        if (f.type == SLOSH_LINK_TIMING) {
            slosh_hil_timing t;
            if (slosh_hil_get_timing(&f, &t) != SLOSH_OK) return;
            // It follows its STATUS (the same token): the boot is that STATUS's.
            for (auto it = totals_.last_by_boot.rbegin(); it != totals_.last_by_boot.rend(); ++it)
                if (it->second.token == t.token) {
                    timing_by_boot_[it->first] = t;
                    break;
                }
            return;
        }
        if (f.type != SLOSH_LINK_OUTPUT) return;
        Sample s;
        if (!decode(f, s)) return;
        ++board_frames_rx_;
        if (first_board_rx_wall_ < 0) first_board_rx_wall_ = now;
        last_board_rx_wall_ = now;
        if (first_tick_ < 0) first_tick_ = s.tick;
        if (last_tick_ >= 0 && s.tick < last_tick_) {  // the board restarted
            ticks_prev_boots_ += last_tick_;
            ++boot_;
            timeouts_seen_ = 0;
            resume_wait_ = have_sp_;
            ++stops_;  // a restarted board is at rest: resume as after a stop
            detach("board restarted");
        }
        if (boot_ == 0 && totals_.last_by_boot.size() == 1) boot_ = totals_.last_by_boot.begin()->first;
        last_tick_ = s.tick;
        clock_.emplace_back(now, board_ticks());
        while (clock_.size() > 2 && clock_.front().first < now - kRateWindow) clock_.pop_front();
        check(s);
        if (law_) law_sample(s, now);
        moving_ = (s.o.flags & SLOSH_CTRL_MOVING) != 0;
        if (resume_wait_ && !moving_ && !frozen_) {
            ++stops_at_rest_;
            ++resumes_;
            resume_wait_ = false;
            sp_pending_ = true;
            send_command(now);
        }
        if (stepping_ && !detached_) {
            if (b0_ < 0) b0_ = board_ticks();
            samples_[board_ticks() - b0_] = s;
        }
    }

    // The law: asked for once the simulation is past --law-tick with the
    // board at rest; its played samples against the plan.
    void law_sample(const Sample &s, double now)
    {
        if (law_start_ < 0) {
            if (frozen_ || !stepping_ || detached_ || b0_ < 0 || board_ticks() - b0_ < opt_.law_tick || !have_sp_ || sp_pending_ ||
                (s.o.flags & (SLOSH_CTRL_MOVING | SLOSH_CTRL_LAW)) != 0)
                return;
            law_start_ = s.tick + kLawLead;
            law_boot_ = boot_;
            if (!totals_.last_by_boot.empty()) law_boot_status_ = totals_.last_by_boot.rbegin()->first;
            slosh_link_frame f;
            slosh_hil_put_law_start(static_cast<uint32_t>(law_start_), &f);
            f.seq = seq_++;
            std::vector<uint8_t> out;
            put(f, out);
            send_bytes(out, now);
            std::fprintf(stderr, "slosh-hil-bridge: law asked to start before board tick %ld\n", law_start_);
            return;
        }
        if (boot_ != law_boot_ || s.tick < law_start_) return;
        const size_t row = std::min(static_cast<size_t>(s.tick - law_start_ + 1), plan_.size() - 1);
        const std::array<double, 4> &r = plan_[row];
        ++law_samples_;
        for (int i = 0; i < 3; ++i) law_pos_err_ = std::max(law_pos_err_, std::fabs(s.o.position[i] - r[static_cast<size_t>(i)]));
        const double gamma = 2 * std::atan2(s.o.quat[3], s.o.quat[0]);
        law_gamma_err_ = std::max(law_gamma_err_, std::fabs(std::remainder(gamma - r[3], 2 * M_PI)));
        law_flag_samples_ += (s.o.flags & SLOSH_CTRL_LAW) != 0;
        // The plan's ticks: law time dt .. (rows - 1) dt, i.e. start .. start + rows - 2.
        plan_flag_samples_ += s.tick - law_start_ + 2 <= static_cast<long>(plan_.size());
    }

    // Finite outputs; the rotation centre (d above the base centre along the
    // container axis) within the active limits; tilt within its bound.
    void check(const Sample &s)
    {
        ++samples_checked_;
        const slosh_ctrl_output &o = s.o;
        const double *all[] = {o.position, o.velocity, o.acceleration, o.quat, o.omega, o.domega};
        const int len[] = {3, 3, 3, 4, 3, 3};
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < len[i]; ++j)
                if (!std::isfinite(all[i][j])) {
                    ++non_finite_;
                    return;
                }
        if (!std::isfinite(o.eta_pmd) || !std::isfinite(o.eta_pen) || !std::isfinite(o.tilt)) {
            ++non_finite_;
            return;
        }
        double R[9];
        slosh_rotation_from_quat(o.quat, R);
        const double r[3] = {R[2] * centre_d_, R[5] * centre_d_, R[8] * centre_d_};
        auto cross = [](const double *a, const double *b, double *c) {
            c[0] = a[1] * b[2] - a[2] * b[1];
            c[1] = a[2] * b[0] - a[0] * b[2];
            c[2] = a[0] * b[1] - a[1] * b[0];
        };
        double wr[3], dwr[3], wwr[3];
        cross(o.omega, r, wr);
        cross(o.domega, r, dwr);
        cross(o.omega, wr, wwr);
        double v2 = 0, a2 = 0;
        for (int i = 0; i < 3; ++i) {
            const double v = o.velocity[i] + wr[i], a = o.acceleration[i] + dwr[i] + wwr[i];
            v2 += v * v;
            a2 += a * a;
        }
        const double vc = std::sqrt(v2), ac = std::sqrt(a2);
        max_vc_ = std::max(max_vc_, vc);
        max_ac_ = std::max(max_ac_, ac);
        max_tilt_ = std::max(max_tilt_, static_cast<double>(o.tilt));
        const double vmax = have_sp_ ? sp_.lin.vel : cfg_.lin.vel, amax = have_sp_ ? sp_.lin.acc : cfg_.lin.acc;
        // Single precision on the board and the frame: 1e-3 relative, 1e-5 absolute.
        if (vc > vmax * 1.001 + 1e-5 || ac > amax * 1.001 + 1e-4 || o.tilt > cfg_.tilt_max + 1e-4) {
            if (limit_violations_++ == 0) {
                char b[200];
                std::snprintf(b, sizeof b, "board tick %ld: centre |v| %.6g (max %.6g), |a| %.6g (max %.6g), tilt %.6g", s.tick, vc,
                              vmax, ac, amax, static_cast<double>(o.tilt));
                first_violation_ = b;
            }
        }
    }

    // ---- simulator steps ----
    static void lerp(const double *a, const double *b, double u, int n, double *out)
    {
        for (int i = 0; i < n; ++i) out[i] = a[i] + u * (b[i] - a[i]);
    }

    slosh_ctrl_output_t at(long k, const Sample &A, const Sample &B, double u, long span)
    {
        slosh_ctrl_output_t m;
        std::memset(&m, 0, sizeof m);
        m.tick = k;
        m.utime = k * 1000;
        const double T = static_cast<double>(span) * kDt;
        const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u, h01 = -2 * u * u * u + 3 * u * u,
                     h11 = u * u * u - u * u;
        for (int i = 0; i < 3; ++i)
            m.position[i] = h00 * A.o.position[i] + h10 * T * A.o.velocity[i] + h01 * B.o.position[i] + h11 * T * B.o.velocity[i];
        lerp(A.o.velocity, B.o.velocity, u, 3, m.velocity);
        lerp(A.o.acceleration, B.o.acceleration, u, 3, m.acceleration);
        double q[4], bq[4];
        std::copy(B.o.quat, B.o.quat + 4, bq);
        double dot = 0;
        for (int i = 0; i < 4; ++i) dot += A.o.quat[i] * bq[i];
        if (dot < 0)
            for (double &x : bq) x = -x;
        lerp(A.o.quat, bq, u, 4, q);
        const double nq = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        for (int i = 0; i < 4; ++i) m.quat[i] = q[i] / nq;
        lerp(A.o.omega, B.o.omega, u, 3, m.omega);
        lerp(A.o.domega, B.o.domega, u, 3, m.domega);
        double R[9];
        slosh_rotation_from_quat(m.quat, R);
        for (int i = 0; i < 3; ++i) m.centre[i] = m.position[i] + R[3 * i + 2] * centre_d_;
        m.tilt = A.o.tilt + u * (B.o.tilt - A.o.tilt);
        m.eta_pmd = A.o.eta_pmd + u * (B.o.eta_pmd - A.o.eta_pmd);
        m.eta_pen = A.o.eta_pen + u * (B.o.eta_pen - A.o.eta_pen);
        m.n_containers = 1;
        m.eta_predicted[0] = m.eta_pmd;
        m.flags = static_cast<int32_t>(u < 1e-12 ? A.o.flags : (A.o.flags | B.o.flags));
        return m;
    }

    void answer_steps()
    {
        while (!steps_.empty() && !detached_) {
            const slosh_step_t s = steps_.front();
            const long last = s.tick + s.count - 1;
            // Frames around the last tick asked for.
            const long hi = (last / kOutputEvery + 1) * kOutputEvery;
            auto upper = samples_.lower_bound(hi);
            if (upper == samples_.end()) return;  // not yet
            slosh_ctrl_output_batch_t b;
            std::memset(&b, 0, sizeof b);
            b.tick = s.tick;
            b.utime = s.tick * 1000;
            b.count = s.count;
            for (long k = s.tick; k <= last; ++k) {
                auto B = samples_.upper_bound(k);
                auto A = std::prev(B);
                if (B == samples_.begin() || A->first > k) A = B;
                const long span = std::max(1L, B->first - A->first);
                if (span > kOutputEvery) ++missing_outputs_;
                const double u = A == B ? 0.0 : static_cast<double>(k - A->first) / static_cast<double>(span);
                b.out[k - s.tick] = at(k, A->second, B->second, u, span);
            }
            slosh_ctrl_output_batch_t_publish(lcm_, SLOSH_CH_OUTPUT_BATCH, &b);
            plant_ticks_ = last + 1;
            steps_.pop_front();
            // Frames no longer needed.
            while (samples_.size() > 2 && std::next(samples_.begin())->first <= s.tick) samples_.erase(samples_.begin());
        }
    }

    bool final_status() const
    {
        auto it = totals_.last_by_boot.rbegin();
        return it != totals_.last_by_boot.rend() && static_cast<long>(it->second.tick) + 5 >= last_tick_;
    }

    // ---- report ----
    // The boards' TIMING frames: the receive pacing, and the tick of every own overrun kept.
    Json timing_report(double core) const
    {
        long worst = 0, paced = 0, own = 0, configuration = 0;
        Json records = Json::array();
        for (const auto &[boot, t] : timing_by_boot_) {
            worst = std::max(worst, static_cast<long>(t.rx_bytes_worst));
            paced += t.rx_paced_periods;
            own += t.own_overruns;
            configuration += t.config_overruns;
            const uint32_t kept = std::min(t.own_overruns, SLOSH_HIL_TIMING_RECORDS);
            for (uint32_t i = 0; i < kept; ++i)
                records.push_back(Json{{"boot", static_cast<long>(boot)},
                                       {"tick", static_cast<long>(t.own_tick[i])},
                                       {"rx_bytes", static_cast<long>(t.own_rx_bytes[i])},
                                       {"late_us", json_number(static_cast<double>(t.own_late[i]) / core * 1e6, "late_us")}});
        }
        return Json{{"rx_bytes_per_period_worst", worst},
                    {"rx_budget_per_period", static_cast<long>(SLOSH_HIL_RX_BYTES_PER_PERIOD)},
                    {"rx_paced_periods", paced},
                    {"own_overruns", own},
                    {"configuration_own_overruns", configuration},
                    {"own_overrun_records", records}};
    }

    void write_report()
    {
        if (opt_.report.empty()) return;
        const slosh_hil_status t = totals_.sum();
        long corrupt = 0, drop = 0, dup = 0, reorder = 0, timeouts = 0, resets = 0;
        Json faults = Json::array();
        for (const FaultEvent &f : faults_) {
            faults.push_back(Json{{"name", f.name}, {"at_tick", f.at}, {"events", f.done}});
            if (f.name == "corrupt") corrupt += f.done;
            if (f.name == "drop") drop += f.done;
            if (f.name == "duplicate") dup += f.done;
            if (f.name == "reorder") reorder += f.done;
            if (f.name == "delay" || f.name == "freeze" || f.name == "cut" || f.name == "host-restart") timeouts += f.done;
            if (f.name == "board-reset") resets += f.done;
        }
        Json expect = Json::array();
        auto want = [&](const char *what, long expected, long seen) {
            expect.push_back(Json{{"counter", what}, {"expected", expected}, {"seen", seen}, {"ok", expected == seen}});
        };
        want("bad_crc + truncated + oversized + bad_type", corrupt, t.bad_crc + t.truncated + t.oversized + t.bad_type);
        want("repeated", dup, t.repeated);
        want("out_of_order", reorder, t.out_of_order);
        want("gaps", corrupt + drop + reorder, t.gaps);
        want("timeouts", timeouts, t.timeouts);
        want("board resets by the watchdog", resets, static_cast<long>(totals_.last_by_boot.size()) - 1);
        want("rejected_setpoints", 0, t.rejected_setpoints);
        // Trial by trial, until the next fault began: a timing fault stops the
        // board once and resumes it once, a board reset boots it once and
        // resumes it, a stream fault stops nothing.
        std::map<std::string, std::pair<long, long>> trials;  // name: trials, with the expected response
        long trials_all = 0, trials_ok = 0;
        Json trial_list = Json::array();  // every trial's outcome, so a failed one can be found
        for (size_t i = 0; i < faults_.size(); ++i) {
            const FaultEvent &f = faults_[i];
            if (f.stops0 < 0) continue;
            const bool next = i + 1 < faults_.size() && faults_[i + 1].stops0 >= 0;
            const long stops = (next ? faults_[i + 1].stops0 : stops_) - f.stops0;
            const long resumes = (next ? faults_[i + 1].resumes0 : resumes_) - f.resumes0;
            const long boots = (next ? faults_[i + 1].boots0 : static_cast<long>(totals_.last_by_boot.size())) - f.boots0;
            bool ok;
            if (f.name == "board-reset") ok = boots == 1 && resumes == 1;
            else if (f.name == "delay" || f.name == "freeze" || f.name == "cut" || f.name == "host-restart")
                ok = stops == 1 && resumes == 1 && boots == 0;
            else ok = stops == 0 && boots == 0;
            const FaultEvent *nf = next ? &faults_[i + 1] : nullptr;
            const long timeouts_d = (nf ? nf->timeouts0 : static_cast<long>(t.timeouts)) - f.timeouts0;
            const long bad_d = (nf ? nf->bad0 : static_cast<long>(slosh_hil_frames_bad(&t))) - f.bad0;
            trial_list.push_back(Json{{"index", static_cast<long>(i)}, {"fault", f.name}, {"board_tick", f.board_tick0},
                                      {"stops", stops}, {"resumes", resumes}, {"boots", boots},
                                      {"timeouts", timeouts_d}, {"frames_bad", bad_d}, {"ok", ok}});
            trials[f.name].first++;
            trials[f.name].second += ok ? 1 : 0;
            ++trials_all;
            trials_ok += ok ? 1 : 0;
        }
        want("fault trials with their expected stop, resume and boot", trials_all, trials_ok);
        // The board checks its law table at boot and starts it in O(1)
        // (scenario_law.h), so the law's start is held to the same deadline as
        // every other tick; the status window around it is also reported
        // under "law".
        // The own overruns of configuration steps at rest (before the host's first command armed a
        // boot's session: booting, checking the built-in table, loading a law; or the tick that
        // re-initialised the controller for a LAW_START) are the configuration's, reported apart
        // (timing.configuration_own_overruns; law.load.own_overruns for a load), not the run's.
        long configuration = 0;
        for (const auto &[boot, tm] : timing_by_boot_) configuration += tm.config_overruns;
        want("deadline overruns of ticks that started on time, outside configuration steps", 0,
             static_cast<long>(t.deadline_overruns) - t.late_start_overruns - configuration);
        long watchdog_boots = 0;
        for (const auto &[bn, s] : totals_.last_by_boot)
            if (s.boot_cause == SLOSH_BOOT_WATCHDOG) ++watchdog_boots;
        want("boots caused by the watchdog", resets, watchdog_boots);
        const double span = last_board_rx_wall_ - first_board_rx_wall_;
        const double rate = span > 0 && board_frames_rx_ > 1
                                ? static_cast<double>(board_ticks() - first_tick_ - static_cast<long>(totals_.last_by_boot.size() > 1 ? 500 * (totals_.last_by_boot.size() - 1) : 0)) / span
                                : 0;
        const double core = t.core_hz ? static_cast<double>(t.core_hz) : 25e6;
        Json j{{"ticks", board_ticks() - (first_tick_ > 0 ? first_tick_ : 0)},
               {"plant_ticks", plant_ticks_},
               {"boots", static_cast<long>(totals_.last_by_boot.size())},
               {"frames_good", t.frames},
               {"frames_bad", slosh_hil_frames_bad(&t)},
               {"board", Json{{"bad_crc", t.bad_crc}, {"oversized", t.oversized}, {"bad_type", t.bad_type},
                              {"truncated", t.truncated}, {"repeated", t.repeated}, {"out_of_order", t.out_of_order},
                              {"gaps", t.gaps}, {"rx_overrun", t.rx_overrun}, {"tx_overrun", t.tx_overrun},
                              {"timeouts", t.timeouts}, {"rejected_setpoints", t.rejected_setpoints},
                              {"bad_frames", t.bad_frames}}},
               {"timeouts", t.timeouts},
               {"deadline_overruns", t.deadline_overruns},
               {"missed_periods", t.missed_periods},
               {"late_start_overruns", t.late_start_overruns},
               {"worst_tick_us", json_number(static_cast<double>(t.worst_tick_cycles) / core * 1e6, "worst_tick_us")},
               {"timing", timing_report(core)},
               {"tick_rate_hz", json_number(rate, "tick_rate_hz")},
               {"round_trip_s", Json{{"median", json_number(percentile(rtt_, 0.5), "median")},
                                     {"p99", json_number(percentile(rtt_, 0.99), "p99")},
                                     {"max", json_number(rtt_.empty() ? 0 : *std::max_element(rtt_.begin(), rtt_.end()), "max")},
                                     {"samples", static_cast<long>(rtt_.size())}}},
               {"faults", faults},
               {"fault_trials", [&] {
                    Json a = Json::array();
                    for (const auto &[name, n] : trials) a.push_back(Json{{"fault", name}, {"trials", n.first}, {"as_expected", n.second}});
                    return a;
                }()},
               {"trials", trial_list},
               {"bad_frame_events", [&] {
                    Json a = Json::array();
                    for (const BadFrameEvent &e : bad_events_)
                        a.push_back(Json{{"boot", static_cast<long>(e.boot)}, {"tick", e.tick}, {"bad_crc", e.bad_crc},
                                         {"truncated", e.truncated}, {"oversized", e.oversized}, {"bad_type", e.bad_type},
                                         {"repeated", e.repeated}, {"out_of_order", e.out_of_order}, {"fault", e.fault}});
                    return a;
                }()},
               {"bad_frame_events_seen", bad_events_seen_},
               {"expected_counters", expect},
               {"limits", Json{{"samples", samples_checked_}, {"violations", limit_violations_}, {"non_finite", non_finite_},
                               {"max_centre_speed", json_number(max_vc_, "v")}, {"max_centre_acc", json_number(max_ac_, "a")},
                               {"max_tilt", json_number(max_tilt_, "tilt")}, {"first_violation", first_violation_}}},
               {"stops", stops_},
               {"stops_at_rest", stops_at_rest_},
               {"resumes", resumes_},
               {"detached", detached_},
               {"missing_outputs", missing_outputs_},
               {"final_moving", moving_},
               {"sim_finished", sim_finished_},
               {"failure", failure_}};
        if (law_) {
            const bool ok = law_start_ >= 0 && law_samples_ > 0 && law_flag_samples_ == plan_flag_samples_ &&
                            law_pos_err_ <= opt_.plan_tol && law_gamma_err_ <= opt_.plan_tol && !moving_;
            j["law"] = Json{{"start_tick", law_start_},
                            {"samples", law_samples_},
                            {"law_flag_samples", law_flag_samples_},
                            {"plan_flag_samples", plan_flag_samples_},
                            {"plan_rows", static_cast<long>(plan_.size())},
                            {"max_position_error", json_number(law_pos_err_, "max_position_error")},
                            {"max_gamma_error", json_number(law_gamma_err_, "max_gamma_error")},
                            {"tolerance", opt_.plan_tol},
                            {"start_window_on_time_overruns", law_start_overruns_},
                            {"source", opt_.law_source},
                            {"load", law_load_},
                            {"ok", ok}};
        }
        write_file_atomic(opt_.report, json_text(j));
    }
};

void usage(FILE *f)
{
    std::fprintf(f,
                 "usage: slosh-hil-bridge --url tcpq://127.0.0.1:PORT --port DEV|tcp:PORT [--baud B] [--build float|fixed]\n"
                 "                        [--ticks N] [--faults a,b,...] [--fault-start TICK] [--report FILE] [--start-timeout-s S]\n"
                 "                        [--law-scenario FILE [--law-source builtin|load] [--law-tick TICK] [--plan-tolerance M]]\n"
                 "Plays the controller towards slosh-arm-sim with a HIL board on the link (see the source's header).\n");
}

}  // namespace

int main(int argc, char **argv)
{
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "slosh-hil-bridge: %s needs a value (or is unknown); see --help\n", a.c_str());
            return 2;
        }
        const std::string v = argv[++i];
        try {
            if (a == "--url") o.url = v;
            else if (a == "--port") o.port = v;
            else if (a == "--baud") o.baud = std::stol(v);
            else if (a == "--build") o.build = v;
            else if (a == "--ticks") o.ticks = std::stol(v);
            else if (a == "--fault-start") o.fault_start = std::stol(v);
            else if (a == "--report") o.report = v;
            else if (a == "--start-timeout-s") o.start_timeout = std::stod(v);
            else if (a == "--law-scenario") o.law_scenario = v;
            else if (a == "--law-tick") o.law_tick = std::stol(v);
            else if (a == "--law-source") o.law_source = v;
            else if (a == "--plan-tolerance") o.plan_tol = std::stod(v);
            else if (a == "--faults") {
                size_t s = 0;
                while (s <= v.size()) {
                    const size_t e = v.find(',', s);
                    const std::string n = v.substr(s, e == std::string::npos ? std::string::npos : e - s);
                    if (!n.empty()) o.faults.push_back(n);
                    if (e == std::string::npos) break;
                    s = e + 1;
                }
            } else {
                std::fprintf(stderr, "slosh-hil-bridge: unknown option %s\n", a.c_str());
                return 2;
            }
        } catch (const std::exception &) {
            std::fprintf(stderr, "slosh-hil-bridge: %s: not a number: %s\n", a.c_str(), v.c_str());
            return 2;
        }
    }
    if (o.url.empty() || o.port.empty() || (o.build != "float" && o.build != "fixed")) {
        usage(stderr);
        return 2;
    }
    try {
        Bridge b(o);
        return b.run();
    } catch (const InputError &e) {
        std::fprintf(stderr, "slosh-hil-bridge: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "slosh-hil-bridge: %s\n", e.what());
        return 1;
    }
}
