// log_export_main.cpp - slosh-log-export: an LCM log of a simulation run as CSV tables.
//
// Reads the event log itself (sync word 0xEDA1DA01, event number, timestamp,
// channel length, data length, channel, data; big-endian) with bounds on
// every length, so that a damaged log is an error, never a huge allocation;
// decodes each message with the generated decoder (length and fingerprint
// checked) and validates it (msg_check.h) before use. Writes into OUTDIR:
//   heights.csv   t, then per container plant_eta_<i>, predicted_eta_<i> [m]
//   tracking.csv  t, position error [m], orientation error [rad], stopping
//   joints.csv    t, q1..q6 [rad], qd1..qd6 [rad/s], flags1..flags6
// and prints one line of counts. Exit: 0, 2 unreadable log or bad arguments,
// 3 the log holds messages that failed decoding or validation (tables are
// still written from the valid ones).
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "msg_check.h"
#include "node_common.h"

namespace {

constexpr uint32_t kSync = 0xEDA1DA01u;
constexpr uint32_t kMaxChannel = 256, kMaxData = 1u << 20;

bool read_be(std::ifstream &f, int n, uint64_t *v)
{
    *v = 0;
    for (int i = 0; i < n; ++i) {
        const int c = f.get();
        if (c == EOF) return false;
        *v = (*v << 8) | static_cast<uint8_t>(c);
    }
    return true;
}

struct Row {
    double t = 0;
    bool have_liquid = false;
    slosh_liquid_state_t liquid{};
};

}  // namespace

int main(int argc, char **argv)
{
    if (argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
        std::printf("usage: slosh-log-export LOG OUTDIR\n\nThe LCM log of a simulation run (slosh sim) as CSV tables in OUTDIR\n"
                    "(heights.csv, tracking.csv, joints.csv); used by `slosh log`.\n");
        return 0;
    }
    if (argc != 3) {
        std::fprintf(stderr, "usage: slosh-log-export LOG OUTDIR (see --help)\n");
        return 2;
    }
    std::ifstream f(argv[1], std::ios::binary);
    if (!f) {
        std::fprintf(stderr, "slosh-log-export: cannot read %s\n", argv[1]);
        return 2;
    }
    const std::string dir = argv[2];
    std::ofstream heights(dir + "/heights.csv"), tracking(dir + "/tracking.csv"), joints(dir + "/joints.csv");
    if (!heights || !tracking || !joints) {
        std::fprintf(stderr, "slosh-log-export: cannot write into %s\n", dir.c_str());
        return 2;
    }
    std::map<long, slosh_ctrl_output_t> outputs;  // predictions by tick, until their row is written
    long events = 0, bad = 0, truncated = 0;
    int containers = 0;
    double dt = 1e-3;
    std::vector<char> data;
    std::string channel;
    bool header_done = false;
    for (;;) {
        uint64_t sync, num, ts, cl, dl;
        if (!read_be(f, 4, &sync)) break;
        if (sync != kSync || !read_be(f, 8, &num) || !read_be(f, 8, &ts) || !read_be(f, 4, &cl) || !read_be(f, 4, &dl) ||
            cl == 0 || cl > kMaxChannel || dl > kMaxData) {
            ++truncated;
            break;
        }
        channel.assign(cl, '\0');
        data.resize(dl);
        f.read(&channel[0], static_cast<std::streamsize>(cl));
        if (dl) f.read(data.data(), static_cast<std::streamsize>(dl));
        if (!f) {
            ++truncated;
            break;
        }
        ++events;
        const int n = static_cast<int>(dl);
        if (channel == SLOSH_CH_CONFIG) {
            slosh_ctrl_config_t m;
            if (slosh_ctrl_config_t_decode(data.data(), 0, n, &m) < 0 || slosh_msg_check_ctrl_config(&m)) {
                ++bad;
                continue;
            }
            dt = m.dt;
            containers = m.n_containers;
        } else if (channel == SLOSH_CH_OUTPUT) {
            slosh_ctrl_output_t m;
            if (slosh_ctrl_output_t_decode(data.data(), 0, n, &m) < 0 || slosh_msg_check_ctrl_output(&m)) {
                ++bad;
                continue;
            }
            outputs[static_cast<long>(m.tick)] = m;
        } else if (channel == SLOSH_CH_LIQUID) {
            slosh_liquid_state_t m;
            if (slosh_liquid_state_t_decode(data.data(), 0, n, &m) < 0 || slosh_msg_check_liquid_state(&m)) {
                ++bad;
                continue;
            }
            if (!header_done) {
                if (containers == 0) containers = m.n_containers;
                heights << "t";
                for (int i = 1; i <= m.n_containers; ++i) heights << ",plant_eta_" << i << ",predicted_eta_" << i;
                heights << "\n";
                header_done = true;
            }
            // The prediction for this state's time: the output of the previous tick.
            const auto it = outputs.find(static_cast<long>(m.tick) - 1);
            char b[64];
            std::snprintf(b, sizeof b, "%.6f", static_cast<double>(m.tick) * dt);
            heights << b;
            for (int i = 0; i < m.n_containers; ++i) {
                const double pred = it != outputs.end() && i < it->second.n_containers ? it->second.eta_predicted[i] : 0.0;
                std::snprintf(b, sizeof b, ",%.9g,%.9g", m.eta[i], pred);
                heights << b;
            }
            heights << "\n";
            if (it != outputs.end()) outputs.erase(outputs.begin(), std::next(it));
        } else if (channel == SLOSH_CH_ARM_STATE) {
            slosh_arm_state_t m;
            if (slosh_arm_state_t_decode(data.data(), 0, n, &m) < 0 || slosh_msg_check_arm_state(&m)) {
                ++bad;
                continue;
            }
            char b[512];
            if (tracking.tellp() == 0) tracking << "t,position_error_m,orientation_error_rad,stopping\n";
            std::snprintf(b, sizeof b, "%.6f,%.9g,%.9g,%d\n", static_cast<double>(m.tick) * dt, m.tracking_error_m,
                          m.tracking_error_rad, m.stopping);
            tracking << b;
            if (joints.tellp() == 0) joints << "t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,flags1,flags2,flags3,flags4,flags5,flags6\n";
            std::snprintf(b, sizeof b, "%.6f", static_cast<double>(m.tick) * dt);
            joints << b;
            for (int j = 0; j < 6; ++j) {
                std::snprintf(b, sizeof b, ",%.9g", m.q[j]);
                joints << b;
            }
            for (int j = 0; j < 6; ++j) {
                std::snprintf(b, sizeof b, ",%.9g", m.qd[j]);
                joints << b;
            }
            for (int j = 0; j < 6; ++j) joints << "," << m.joint_flags[j];
            joints << "\n";
        }
    }
    heights.close();
    tracking.close();
    joints.close();
    if (!heights || !tracking || !joints) {
        std::fprintf(stderr, "slosh-log-export: writing the tables failed\n");
        return 2;
    }
    std::printf("events %ld, rejected %ld, damaged tail %ld, containers %d\n", events, bad, truncated, containers);
    if (events == 0) {
        std::fprintf(stderr, "slosh-log-export: %s holds no LCM event\n", argv[1]);
        return 2;
    }
    return bad || truncated ? 3 : 0;
}
