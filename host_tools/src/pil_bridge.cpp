// pil_bridge.cpp - QEMU processor-in-the-loop bridge (see header).
#include "pil_bridge.hpp"

#include "slosh/slosh_session.h"
#include "slosh/slosh_session_q31.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

extern char **environ;

namespace slosh {

namespace {

constexpr size_t kSlot = 80;  // must match firmware/mcu/pil_main.c
constexpr size_t kReply = SLOSH_LINK_OUTPUT_SIZE + SLOSH_LINK_OVERHEAD;

void write_all(int fd, const uint8_t *p, size_t n)
{
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) throw std::runtime_error("pil: write to the firmware failed");
        p += w;
        n -= static_cast<size_t>(w);
    }
}

bool read_all(int fd, uint8_t *p, size_t n)
{
    while (n > 0) {
        const ssize_t r = ::read(fd, p, n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return false;
        p += r;
        n -= static_cast<size_t>(r);
    }
    return true;
}

}  // namespace

std::vector<std::vector<uint8_t>> build_pil_slots(const std::vector<TimedFrame> &frames, long ticks,
                                                  const PilFaults &faults)
{
    std::vector<std::vector<uint8_t>> slots;
    size_t next = 0;
    uint16_t seq = 0;
    for (long k = 0; k < ticks; ++k) {
        slosh_link_frame f;
        if (next < frames.size() && frames[next].tick == k) {
            f = frames[next].frame;
            ++next;
        } else {
            f.type = SLOSH_LINK_TICK;
            f.len = 0;
        }
        f.seq = seq;
        if (faults.repeat_every > 0 && k > 0 && k % faults.repeat_every == 0) f.seq = static_cast<uint16_t>(seq - 1);
        else ++seq;
        std::vector<uint8_t> slot(kSlot, 0);
        const bool silent = faults.silence_from >= 0 && k >= faults.silence_from && k < faults.silence_from + faults.silence_ticks;
        if (!silent) {
            const size_t n = slosh_link_encode(&f, slot.data(), slot.size());
            if (n == 0) throw std::runtime_error("pil: frame does not fit a slot");
            if (faults.corrupt_every > 0 && k % faults.corrupt_every == faults.corrupt_every - 1)
                slot[2 + static_cast<size_t>(k) % (n - 2)] ^= 0x5A;
        }
        slots.push_back(slot);
    }
    return slots;
}

PilRun run_pil(const std::string &qemu, const std::string &elf, const std::vector<std::vector<uint8_t>> &slots)
{
    PilRun res;
    const long ticks = static_cast<long>(slots.size());
    char tmpl[] = "/tmp/slosh_pil_XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("pil: cannot create a temporary folder");
    const std::string dir = tmpl;
    struct Cleanup {
        std::string d;
        ~Cleanup()
        {
            std::error_code ec;
            std::filesystem::remove_all(d, ec);
        }
    } cleanup{dir};
    const std::string in = dir + "/pil_in", out = dir + "/pil_out", log = dir + "/qemu.out";
    if (::mkfifo(in.c_str(), 0600) != 0 || ::mkfifo(out.c_str(), 0600) != 0)
        throw std::runtime_error("pil: cannot create FIFOs");
    const std::string elf_abs = std::filesystem::absolute(elf).string();
    std::vector<std::string> args = {qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none",
                                     "-semihosting-config", "enable=on,target=native", "-icount", "shift=0,sleep=off",
                                     "-kernel", elf_abs};
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addchdir_np(&fa, dir.c_str());
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid;
    const int sp = posix_spawnp(&pid, qemu.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (sp != 0) throw std::runtime_error("pil: cannot start " + qemu + " (install qemu-system-arm; scripts/setup.sh does)");
    // Same order as the firmware: pil_in, then pil_out.
    const int fin = ::open(in.c_str(), O_WRONLY);
    const int fout = fin >= 0 ? ::open(out.c_str(), O_RDONLY) : -1;
    if (fin < 0 || fout < 0) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
        throw std::runtime_error("pil: cannot open the FIFOs");
    }
    slosh_link_parser parser;
    slosh_link_parser_init(&parser);
    bool ok = true;
    for (long k = 0; k < ticks && ok; ++k) {
        write_all(fin, slots[static_cast<size_t>(k)].data(), kSlot);
        uint8_t reply[kReply];
        if (!read_all(fout, reply, kReply)) {
            ok = false;
            break;
        }
        for (uint8_t b : reply) slosh_link_parser_push(&parser, b);
        slosh_link_frame f;
        if (!slosh_link_parser_next(&parser, &f) || f.type != SLOSH_LINK_OUTPUT || f.len != SLOSH_LINK_OUTPUT_SIZE ||
            f.seq != static_cast<uint16_t>(k)) {
            ok = false;
            break;
        }
        res.replies.push_back(f);
    }
    ::close(fin);
    ::close(fout);
    int status = 0;
    ::waitpid(pid, &status, 0);
    res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream lf(log);
    std::string line;
    while (std::getline(lf, line))
        if (line.rfind("pil (", 0) == 0) res.firmware_report = line;
    if (!ok) throw std::runtime_error("pil: the firmware stopped answering (exit code " + std::to_string(res.exit_code) + ")");
    return res;
}

namespace {

// Replays slots through a host parser and a session of either build.
template <class Session, class Output, class Step, class Put>
std::vector<slosh_link_frame> replay(Session &session, const std::vector<std::vector<uint8_t>> &slots, Step step, Put put)
{
    slosh_link_parser parser;
    slosh_link_parser_init(&parser);
    std::vector<slosh_link_frame> out;
    for (size_t k = 0; k < slots.size(); ++k) {
        slosh_link_frame f;
        const int have = slosh_link_parser_take_slot(&parser, slots[k].data(), slots[k].size(), &f);
        Output o;
        step(&session, have ? &f : nullptr, &o);
        slosh_link_frame reply;
        put(&o, static_cast<uint32_t>(k), &reply);
        reply.seq = static_cast<uint16_t>(k);
        out.push_back(reply);
    }
    return out;
}

}  // namespace

std::vector<slosh_link_frame> run_host_mirror(const slosh_ctrl_config &cfg, const std::vector<std::vector<uint8_t>> &slots)
{
    auto ctrl = std::make_unique<slosh_ctrl>();
    if (slosh_ctrl_init(ctrl.get(), &cfg) != SLOSH_OK) throw std::runtime_error("pil: host configuration");
    slosh_session session;
    slosh_session_init(&session, ctrl.get(), 100);
    // The double build encodes its outputs in the same words (rounded to float).
    return replay<slosh_session, slosh_ctrl_output>(session, slots, slosh_session_tick, slosh_link_put_output);
}

std::vector<slosh_link_frame> run_host_mirror_q31(const slosh_ctrl_q31_config &cfg,
                                                  const std::vector<std::vector<uint8_t>> &slots)
{
    auto ctrl = std::make_unique<slosh_ctrl_q31>();
    if (slosh_ctrl_q31_init(ctrl.get(), &cfg) != SLOSH_OK) throw std::runtime_error("pil: fixed-point configuration");
    slosh_session_q31 session;
    slosh_session_q31_init(&session, ctrl.get(), 100);
    return replay<slosh_session_q31, slosh_ctrl_q31_output>(session, slots, slosh_session_q31_tick,
                                                            slosh_link_put_output_q31);
}

std::vector<CommandedSample> decode_outputs(const std::vector<slosh_link_frame> &frames)
{
    std::vector<CommandedSample> out;
    for (size_t k = 0; k < frames.size(); ++k) {
        CommandedSample s{};
        uint32_t tick;
        if (slosh_link_get_output(&frames[k], &s.out, &tick) != SLOSH_OK) throw std::runtime_error("pil: bad output frame");
        s.t = static_cast<double>(k + 1) * 1e-3;
        slosh_quat_to_matrix(s.out.quat, s.out.rot);
        out.push_back(s);
    }
    return out;
}

std::vector<CommandedSample> decode_outputs_q31(const std::vector<slosh_link_frame> &frames,
                                                const slosh_ctrl_q31_config &cfg)
{
    const int *L = cfg.lin_fmt.level_shift;
    std::vector<CommandedSample> out;
    for (size_t k = 0; k < frames.size(); ++k) {
        slosh_ctrl_q31_output q;
        uint32_t tick;
        if (slosh_link_get_output_q31(&frames[k], &q, &tick) != SLOSH_OK) throw std::runtime_error("pil: bad output frame");
        CommandedSample s{};
        s.t = static_cast<double>(k + 1) * 1e-3;
        for (int i = 0; i < 3; ++i) {
            s.out.position[i] = std::ldexp(q.position[i], -L[0]);
            s.out.velocity[i] = std::ldexp(q.velocity[i], -L[1]);
            s.out.acceleration[i] = std::ldexp(q.acceleration[i], -L[2]);
            s.out.omega[i] = std::ldexp(q.omega[i], -cfg.tilt.omega_shift);
            s.out.domega[i] = std::ldexp(q.domega[i], -cfg.tilt.domega_shift);
        }
        for (int i = 0; i < 4; ++i) s.out.quat[i] = std::ldexp(q.quat[i], -30);
        slosh_quat_to_matrix(s.out.quat, s.out.rot);
        s.out.eta_pmd = std::ldexp(q.eta_pmd, -L[0]);
        s.out.eta_pen = std::ldexp(q.eta_pen, -L[0]);
        s.out.tilt = static_cast<double>(q.tilt) * 3.14159265358979323846 / 2147483648.0;
        s.out.flags = q.flags;
        out.push_back(s);
    }
    return out;
}

}  // namespace slosh
