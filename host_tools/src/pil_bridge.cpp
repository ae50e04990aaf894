// pil_bridge.cpp - QEMU processor-in-the-loop bridge (see header).
#include "pil_bridge.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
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

CommandedSample sample_of(const slosh_ctrl_output &o, double t)
{
    CommandedSample s;
    s.t = t;
    s.out = o;
    slosh_quat_to_matrix(s.out.quat, s.out.rot);
    return s;
}

std::vector<std::vector<uint8_t>> build_slots(const std::vector<TimedSetpoint> &setpoints, long ticks,
                                              const PilFaults &faults, std::vector<slosh_link_frame> *sent)
{
    std::vector<std::vector<uint8_t>> slots;
    size_t next = 0;
    uint16_t seq = 0;
    for (long k = 0; k < ticks; ++k) {
        slosh_link_frame f;
        if (next < setpoints.size() && setpoints[next].tick == k) {
            slosh_link_put_setpoint(&setpoints[next].sp, &f);
            ++next;
        } else {
            f.type = SLOSH_LINK_TICK;
            f.len = 0;
        }
        f.seq = seq;
        if (faults.repeat_every > 0 && k > 0 && k % faults.repeat_every == 0) f.seq = static_cast<uint16_t>(seq - 1);
        else ++seq;
        sent->push_back(f);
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

}  // namespace

PilResult run_pil(const std::string &qemu, const std::string &elf, const std::vector<TimedSetpoint> &setpoints,
                  long ticks, const PilFaults &faults)
{
    PilResult res;
    res.slots = build_slots(setpoints, ticks, faults, &res.sent);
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
    const double dt = 1e-3;
    bool ok = true;
    for (long k = 0; k < ticks && ok; ++k) {
        write_all(fin, res.slots[static_cast<size_t>(k)].data(), kSlot);
        uint8_t reply[kReply];
        if (!read_all(fout, reply, kReply)) {
            ok = false;
            break;
        }
        for (uint8_t b : reply) slosh_link_parser_push(&parser, b);
        slosh_link_frame f;
        slosh_ctrl_output o{};
        uint32_t tick = 0;
        if (!slosh_link_parser_next(&parser, &f) || slosh_link_get_output(&f, &o, &tick) != SLOSH_OK ||
            tick != static_cast<uint32_t>(k)) {
            ok = false;
            break;
        }
        res.samples.push_back(sample_of(o, static_cast<double>(k + 1) * dt));
    }
    ::close(fin);
    ::close(fout);
    int status = 0;
    ::waitpid(pid, &status, 0);
    res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream lf(log);
    std::string line;
    while (std::getline(lf, line))
        if (line.rfind("pil:", 0) == 0) res.firmware_report = line;
    if (!ok) throw std::runtime_error("pil: the firmware stopped answering (exit code " + std::to_string(res.exit_code) + ")");
    return res;
}

std::vector<CommandedSample> run_host_mirror(const slosh_ctrl_config &cfg, const std::vector<std::vector<uint8_t>> &slots)
{
    auto ctrl = std::make_unique<slosh_ctrl>();
    if (slosh_ctrl_init(ctrl.get(), &cfg) != SLOSH_OK) throw std::runtime_error("pil: host configuration");
    slosh_session session;
    slosh_session_init(&session, ctrl.get(), 100);
    slosh_link_parser parser;
    slosh_link_parser_init(&parser);
    std::vector<CommandedSample> out;
    for (size_t k = 0; k < slots.size(); ++k) {
        slosh_link_frame f;
        const int have = slosh_link_parser_take_slot(&parser, slots[k].data(), slots[k].size(), &f);
        slosh_ctrl_output o;
        slosh_session_tick(&session, have ? &f : nullptr, &o);
        out.push_back(sample_of(o, static_cast<double>(k + 1) * 1e-3));
    }
    return out;
}

}  // namespace slosh
