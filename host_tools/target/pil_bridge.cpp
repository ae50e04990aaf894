// pil_bridge.cpp - QEMU processor-in-the-loop bridge (see header).
#include "pil_bridge.hpp"

#include "slosh/slosh_session.h"
#include "slosh/slosh_qdesign.h"
#include "slosh/slosh_session_q31.h"

#include "signal_cleanup.hpp"
#include "target_link.hpp"
#include "temp_dir.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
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

namespace slosh {

namespace {

constexpr size_t kSlot = 80;  // must match firmware/mcu/pil_main.c
constexpr size_t kReply = SLOSH_LINK_OUTPUT_SIZE + SLOSH_LINK_OVERHEAD;
constexpr int kSliceMs = 20;  // how often a wait checks that QEMU still runs

using Clock = std::chrono::steady_clock;

std::string seconds(double s)
{
    char b[32];
    std::snprintf(b, sizeof b, "%g s", s);
    return b;
}

// QEMU as a child: reaped, or killed and reaped, on every way out.
class Qemu {
public:
    // Takes over a child started by spawn_tracked().
    Qemu(const std::string &name, pid_t pid, int handle, const std::string &log)
        : name_(name), pid_(pid), log_(log), handle_(handle)
    {
    }
    ~Qemu()
    {
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            int st;
            while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
            }
        }
        cleanup_forget(handle_);
    }
    Qemu(const Qemu &) = delete;
    Qemu &operator=(const Qemu &) = delete;
    // Throws if QEMU has ended (`when`: what the bridge was waiting for).
    void check_running(const std::string &when)
    {
        if (poll_exit()) throw std::runtime_error(ended(when));
    }
    // True once QEMU has ended; exit_code() is then valid.
    bool poll_exit()
    {
        if (pid_ <= 0) return true;
        int st = 0;
        const pid_t w = ::waitpid(pid_, &st, WNOHANG);
        if (w == 0 || (w < 0 && errno == EINTR)) return false;
        code_ = w == pid_ && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        signal_ = w == pid_ && WIFSIGNALED(st) ? WTERMSIG(st) : 0;
        pid_ = -1;
        return true;
    }
    int exit_code() const { return code_; }
    std::string ended(const std::string &when) const
    {
        std::string m = "pil: " + name_ + (signal_ ? " was killed by signal " + std::to_string(signal_)
                                                   : " exited with code " + std::to_string(code_)) +
                        " " + when;
        const std::string first = first_log_line();
        return first.empty() ? m : m + ": " + first;
    }
    // QEMU's first line of output, control characters replaced.
    std::string first_log_line() const
    {
        std::ifstream f(log_);
        std::string line;
        std::getline(f, line);
        if (line.size() > 200) line.resize(200);
        for (char &c : line)
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
        return line;
    }

private:
    std::string name_;
    pid_t pid_;
    std::string log_;
    int handle_;
    int code_ = -1, signal_ = 0;
};

// A write to a FIFO whose reader has gone fails with EPIPE instead of killing the tool.
struct IgnoreSigpipe {
    struct sigaction old;
    IgnoreSigpipe()
    {
        struct sigaction sa;
        std::memset(&sa, 0, sizeof sa);
        sa.sa_handler = SIG_IGN;
        sigemptyset(&sa.sa_mask);
        ::sigaction(SIGPIPE, &sa, &old);
    }
    ~IgnoreSigpipe() { ::sigaction(SIGPIPE, &old, nullptr); }
};

uint32_t get_le(const unsigned char *p, int bytes)
{
    uint32_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}

}  // namespace

std::string pil_image_problem(const std::string &path)
{
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return std::string("cannot read it: ") + std::strerror(errno);
    if (!S_ISREG(st.st_mode)) return "not a regular file";
    std::ifstream f(path, std::ios::binary);
    if (!f) return "cannot read it";
    unsigned char h[52] = {0};
    f.read(reinterpret_cast<char *>(h), sizeof h);
    if (f.gcount() < 52 || std::memcmp(h, "\x7f" "ELF", 4) != 0) return "not an ELF file";
    if (h[4] != 1 || h[5] != 1 || get_le(h + 18, 2) != 40) return "not a 32-bit little-endian ARM ELF image";
    if (get_le(h + 16, 2) != 2) return "not an executable ELF image";
    const uint64_t phoff = get_le(h + 28, 4), phentsize = get_le(h + 42, 2), phnum = get_le(h + 44, 2);
    if (phnum == 0 || phentsize < 32 || phoff + phnum * phentsize > static_cast<uint64_t>(st.st_size))
        return "an ELF image without a complete program header table";
    return "";
}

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

PilRun run_pil(const std::string &qemu, const std::string &elf, const std::vector<std::vector<uint8_t>> &slots,
               double timeout, const std::vector<std::string> &image_args)
{
    std::string semihosting = "enable=on,target=native";
    // argv[0] is a fixed word, not the image's file name: QEMU splits the option at commas, and the
    // image reads its command line word by word.
    if (!image_args.empty()) semihosting += ",arg=slosh_pil";
    for (const std::string &a : image_args) {
        if (a.empty() || a.find_first_of(", ") != std::string::npos)
            throw std::runtime_error("pil: an image argument must be one word without commas");
        semihosting += ",arg=" + a;
    }
    PilRun res;
    const long ticks = static_cast<long>(slots.size());
    TempDir dir("slosh_pil_");
    const std::string in = dir.file("pil_in"), out = dir.file("pil_out"), log = dir.file("qemu.out");
    if (::mkfifo(in.c_str(), 0600) != 0 || ::mkfifo(out.c_str(), 0600) != 0)
        throw std::runtime_error("pil: cannot create FIFOs");
    const std::string elf_abs = std::filesystem::absolute(elf).string();
    std::vector<std::string> args = {qemu, "-M", "mps2-an386", "-nographic", "-monitor", "none",
                                     "-semihosting-config", semihosting, "-icount", "shift=0,sleep=off",
                                     "-kernel", elf_abs};
    std::vector<char *> argv;
    for (auto &a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addchdir_np(&fa, dir.path().c_str());
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid;
    int handle;
    const int sp = spawn_tracked(&pid, &handle, qemu.c_str(), &fa, argv.data());
    posix_spawn_file_actions_destroy(&fa);
    if (sp != 0) throw std::runtime_error("pil: cannot start " + qemu + " (install qemu-system-arm; scripts/setup.sh does)");
    Qemu q(qemu, pid, handle, log);
    const IgnoreSigpipe no_sigpipe;
    // The image opens pil_in, then pil_out; the link opens them in that order.
    std::string at = "before opening its link";
    std::unique_ptr<TargetLink> link;
    // The link's messages, with the tick; QEMU's end (its own message) as it is.
    auto with_context = [&](const std::runtime_error &e) {
        const std::string m = e.what();
        return std::runtime_error(m.rfind("pil: ", 0) == 0 ? m : "pil: " + m + " " + at);
    };
    try {
        link = open_fifo_link(in, out, timeout, [&] { q.check_running(at); });
    } catch (const std::runtime_error &e) {
        throw with_context(e);
    }
    slosh_link_parser parser;
    slosh_link_parser_init(&parser);
    for (long k = 0; k < ticks; ++k) {
        at = "at tick " + std::to_string(k);
        uint8_t reply[kReply];
        try {
            link->write_all(slots[static_cast<size_t>(k)].data(), kSlot, timeout);
            link->read_exact(reply, kReply, timeout);
        } catch (const std::runtime_error &e) {
            throw with_context(e);
        }
        for (uint8_t b : reply) slosh_link_parser_push(&parser, b);
        slosh_link_frame f;
        if (!slosh_link_parser_next(&parser, &f) || f.type != SLOSH_LINK_OUTPUT || f.len != SLOSH_LINK_OUTPUT_SIZE ||
            f.seq != static_cast<uint16_t>(k))
            throw std::runtime_error("pil: the firmware's answer " + at + " is not the expected OUTPUT frame");
        res.replies.push_back(f);
    }
    // End of file on pil_in: the image prints its counters and exits.
    link->close();
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout));
    while (!q.poll_exit()) {
        if (Clock::now() > end) throw std::runtime_error("pil: the firmware did not exit within " + seconds(timeout) + " after the run");
        ::usleep(kSliceMs * 1000);
    }
    res.exit_code = q.exit_code();
    std::ifstream lf(log);
    std::string line;
    while (std::getline(lf, line))
        if (line.rfind("pil (", 0) == 0) res.firmware_report = line;
    return res;
}

namespace {

// Replays slots through a host parser and a session of either build.
// `before(k)` runs right before tick k.
template <class Session, class Output, class Step, class Put, class Before>
std::vector<slosh_link_frame> replay(Session &session, const std::vector<std::vector<uint8_t>> &slots, Step step, Put put,
                                     Before before)
{
    slosh_link_parser parser;
    slosh_link_parser_init(&parser);
    std::vector<slosh_link_frame> out;
    for (size_t k = 0; k < slots.size(); ++k) {
        before(static_cast<long>(k));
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

std::vector<slosh_link_frame> run_host_mirror(const slosh_ctrl_config &cfg, const std::vector<std::vector<uint8_t>> &slots,
                                              const slosh_law *law, long law_tick)
{
    auto ctrl = std::make_unique<slosh_ctrl>();
    if (slosh_ctrl_init(ctrl.get(), &cfg) != SLOSH_OK) throw std::runtime_error("pil: host configuration");
    slosh_session session;
    slosh_session_init(&session, ctrl.get(), 100);
    auto before = [&](long k) {
        if (law == nullptr || k != law_tick) return;
        const slosh_status st = slosh_ctrl_play_law(ctrl.get(), law);
        if (st != SLOSH_OK) throw std::runtime_error(std::string("pil: the host build refused the law: ") + slosh_status_str(st));
    };
    // The double build encodes its outputs in the same words (rounded to float).
    return replay<slosh_session, slosh_ctrl_output>(session, slots, slosh_session_tick, slosh_link_put_output, before);
}

std::vector<slosh_link_frame> run_host_mirror_q31(const slosh_ctrl_q31_config &cfg,
                                                  const std::vector<std::vector<uint8_t>> &slots,
                                                  const slosh_law_q31 *law, long law_tick)
{
    auto ctrl = std::make_unique<slosh_ctrl_q31>();
    if (slosh_ctrl_q31_init(ctrl.get(), &cfg) != SLOSH_OK) throw std::runtime_error("pil: fixed-point configuration");
    slosh_session_q31 session;
    slosh_session_q31_init(&session, ctrl.get(), 100);
    auto before = [&](long k) {
        if (law == nullptr || k != law_tick) return;
        const slosh_status st = slosh_ctrl_q31_play_law(ctrl.get(), law);
        if (st != SLOSH_OK)
            throw std::runtime_error(std::string("pil: the host fixed-point build refused the law: ") + slosh_status_str(st));
    };
    return replay<slosh_session_q31, slosh_ctrl_q31_output>(session, slots, slosh_session_q31_tick,
                                                            slosh_link_q31_put_output, before);
}

std::vector<CommandedSample> decode_outputs(const std::vector<slosh_link_frame> &frames)
{
    std::vector<CommandedSample> out;
    for (size_t k = 0; k < frames.size(); ++k) {
        CommandedSample s{};
        uint32_t tick;
        if (slosh_link_get_output(&frames[k], &s.out, &tick) != SLOSH_OK) throw std::runtime_error("pil: bad output frame");
        s.t = static_cast<double>(k + 1) * 1e-3;
        slosh_rotation_from_quat(s.out.quat, s.out.rot);
        out.push_back(s);
    }
    return out;
}

std::vector<CommandedSample> decode_outputs_q31(const std::vector<slosh_link_frame> &frames,
                                                const slosh_ctrl_q31_config &cfg)
{
    std::vector<CommandedSample> out;
    for (size_t k = 0; k < frames.size(); ++k) {
        slosh_ctrl_q31_output q;
        uint32_t tick;
        if (slosh_link_q31_get_output(&frames[k], &q, &tick) != SLOSH_OK) throw std::runtime_error("pil: bad output frame");
        CommandedSample s{};
        s.t = static_cast<double>(k + 1) * 1e-3;
        slosh_qdesign_output_to_real(&cfg, &q, &s.out);
        out.push_back(s);
    }
    return out;
}

}  // namespace slosh
