// Hostile input to the `slosh` tool: inputs that would exhaust memory or
// time, runs that cannot reach what was asked, and malformed bytes and
// options. Every case must end quickly with a one-line message on stderr,
// the documented exit code and no output file.
//
// The tool is started with fork/exec (no shell, so arguments may hold any
// byte), with a wall-clock timeout after which the child is killed by its pid.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commanded_motion.hpp"
#include "limits.hpp"
#include "text_escape.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define SLOSH_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLOSH_TEST_ASAN 1
#endif
#endif

namespace fs = std::filesystem;

namespace {

// A string literal with its embedded NUL bytes.
template <size_t N>
std::string bytes(const char (&s)[N])
{
    return std::string(s, N - 1);
}

struct CliRun {
    int code;  // exit code; -1 killed by a signal, -2 timed out
    std::string out, err;
    double seconds;
};

std::string slurp(const std::string &p)
{
    std::ifstream f(p, std::ios::binary);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

bool exists(const std::string &p) { return fs::exists(fs::symlink_status(p)); }

// A fresh directory per test process (CTest runs the tests in parallel).
const std::string &dir()
{
    static const std::string d = [] {
        std::string t = ::testing::TempDir() + "/slosh_cli_input_" + std::to_string(static_cast<long>(::getpid()));
        fs::remove_all(t);
        fs::create_directories(t);
        return t;
    }();
    return d;
}

std::string tmp(const std::string &name) { return dir() + "/" + name; }

double now_s()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs slosh with these arguments; kills it after `timeout` seconds.
CliRun run_tool(const std::vector<std::string> &args, double timeout = 30)
{
    const std::string o = tmp("stdout"), e = tmp("stderr");
    const double t0 = now_s();
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int in = ::open("/dev/null", O_RDONLY);
        const int fo = ::open(o.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int fe = ::open(e.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in < 0 || fo < 0 || fe < 0) ::_exit(126);
        ::dup2(in, 0);
        ::dup2(fo, 1);
        ::dup2(fe, 2);
#ifndef SLOSH_TEST_ASAN
        // Without the fix some of these inputs allocate without bound: fail
        // fast instead of swapping (ASan needs its address space, so only here).
        rlimit lim{static_cast<rlim_t>(3) << 30, static_cast<rlim_t>(3) << 30};
        ::setrlimit(RLIMIT_AS, &lim);
#endif
        std::vector<char *> argv;
        std::string prog = SLOSH_CLI_PATH;
        argv.push_back(prog.data());
        std::vector<std::string> copy = args;
        for (auto &a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(prog.c_str(), argv.data());
        ::_exit(127);
    }
    int st = 0;
    bool timed_out = false;
    for (;;) {
        const pid_t w = ::waitpid(pid, &st, WNOHANG);
        if (w == pid) break;
        if (now_s() - t0 > timeout) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &st, 0);
            timed_out = true;
            break;
        }
        ::usleep(5000);
    }
    CliRun r;
    r.code = timed_out ? -2 : (WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    r.out = slurp(o);
    r.err = slurp(e);
    r.seconds = now_s() - t0;
    return r;
}

void write(const std::string &path, const std::string &text) { std::ofstream(path, std::ios::binary) << text; }

std::string show(const std::vector<std::string> &args)
{
    std::string s;
    for (const auto &a : args) s += " " + slosh::printable(a);
    return s;
}

// True if every byte of the message is printable and only the last is a newline.
bool one_printable_line(const std::string &s)
{
    if (s.empty() || s.back() != '\n') return false;
    for (size_t i = 0; i + 1 < s.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c < 0x20 || c > 0x7e) return false;
    }
    return true;
}

// Exit code `code`, one printable line on stderr containing `fragment`, and
// no output file at `out`.
void expect_refused(const std::vector<std::string> &args, int code, const std::string &fragment,
                    const std::string &out, double max_seconds = 20)
{
    fs::remove(out);
    const CliRun r = run_tool(args, max_seconds + 10);
    EXPECT_EQ(r.code, code) << show(args) << "\nstderr: " << slosh::printable(r.err);
    EXPECT_TRUE(one_printable_line(r.err)) << show(args) << "\nstderr: " << slosh::printable(r.err);
    EXPECT_NE(r.err.find(fragment), std::string::npos)
        << show(args) << "\nexpected '" << fragment << "' in: " << slosh::printable(r.err);
    EXPECT_FALSE(exists(out)) << "output written despite the error:" << show(args);
    EXPECT_LT(r.seconds, max_seconds) << show(args);
}

const std::string kHeader = "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n";
const std::string kRow0 = "0,0,0,0,0,0,0,0,0,0,0,0,0\n";

std::string two_rows(const std::string &t_end) { return kHeader + kRow0 + t_end + ",0,0,0,0,0,0,0,0,0,0,0,0\n"; }

}  // namespace

// ---------------------------------------------------------------------------
// Resource exhaustion: sample counts are bounded before anything is allocated.

TEST(CliInput, LongSpansAndRatesAreRefusedBeforeAllocating)
{
    const std::string out = tmp("long.csv");
    for (const char *span : {"1e5", "1e6", "1e9", "1e16", "1e17", "1e300"}) {
        const std::string f = tmp(std::string("span_") + span + ".csv");
        write(f, two_rows(span));
        expect_refused({"estimate", "--motion", f, "--out", out}, 2, "samples", out);
    }
    const std::string small = tmp("small.csv");
    write(small, two_rows("1"));
    expect_refused({"estimate", "--motion", small, "--rate", "1e9", "--out", out}, 2, "samples", out);
    expect_refused({"estimate", "--motion", small, "--rest", "1e9", "--out", out}, 2, "samples", out);
    expect_refused({"estimate", "--motion", small, "--rest", "1e308", "--out", out}, 2, "", out);
    expect_refused({"estimate", "--path", "Sg", "--duration", "1e9", "--out", out}, 2, "samples", out);
    expect_refused({"estimate", "--path", "Sg", "--rate", "1e9", "--out", out}, 2, "samples", out);
    expect_refused({"estimate", "--path", "Sg", "--rest", "1e9", "--out", out}, 2, "samples", out);
    expect_refused({"estimate", "--path", "Sg", "--duration", "1e9", "--fixed-point", "--out", out}, 2, "samples",
                   out);
    expect_refused({"estimate", "--motion", small, "--rate", "1e-310", "--out", out}, 2, "--rate", out);
    expect_refused({"bench", "--seconds", "1e9", "--repeat", "1"}, 2, "samples", out);
    // The message names the limit.
    const CliRun r = run_tool({"estimate", "--motion", small, "--rate", "1e9", "--out", out});
    EXPECT_NE(r.err.find("1e+07"), std::string::npos) << r.err;
    // Just inside the limit still runs (1e7 samples would take too long here:
    // 5e5 samples).
    const CliRun ok = run_tool({"estimate", "--motion", small, "--rate", "2e5", "--rest", "1.5", "--out", out});
    EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST(CliInput, ValidationDurationIsBounded)
{
    const std::string src = std::string(SLOSH_TEST_DATA_DIR) + "/validation/LE_2D_0m_5s_900deg";
    const std::string data = tmp("vdata"), run = data + "/run";
    fs::create_directories(run);
    fs::copy_file(src + "/motion.csv", run + "/motion.csv", fs::copy_options::overwrite_existing);
    fs::copy_file(src + "/measured.csv", run + "/measured.csv", fs::copy_options::overwrite_existing);
    write(run + "/meta.json", "{\"kind\": \"scara\", \"duration\": 1e9, \"radius\": 0.049, \"height\": 0.08}\n");
    const std::string js = tmp("v.json");
    expect_refused({"validate", "--data", data, "--modes", "1", "--json", js}, 2, "samples", js);
}

TEST(CliInput, SmoothingWindowIsBounded)
{
    // 40 000 position-only samples with a window over all of them: without a
    // bound this is 1.6e9 fitted points.
    std::ostringstream os;
    os << "t,x,y,z,theta\n";
    for (int k = 0; k < 40000; ++k) os << k * 1e-3 << ",0,0,0,0\n";
    const std::string f = tmp("pos.csv"), out = tmp("pos_out.csv");
    write(f, os.str());
    expect_refused({"estimate", "--motion", f, "--smooth-window", "1e6", "--out", out}, 2, "--smooth-window", out, 10);
}

TEST(CliInput, OnlineRestIsBounded)
{
    const std::string out = tmp("rest.csv");
    expect_refused({"online", "--to", "0.1,0,0", "--rest", "1e300", "--out", out}, 2, "--rest", out);
    expect_refused({"online", "--to", "0.1,0,0", "--rest", "1e9", "--out", out}, 2, "--rest", out);
}

// ---------------------------------------------------------------------------
// A run that cannot do what was asked says so and fails.

namespace {

// Either the setpoint is rejected (exit 2) or the move runs into the time
// limit (exit 1); never exit 0 short of the target, never an output file.
void expect_online_fails(const std::vector<std::string> &limits)
{
    const std::string out = tmp("slow.csv");
    std::vector<std::string> args = {"online", "--to", "0.3,0,0", "--out", out};
    args.insert(args.end(), limits.begin(), limits.end());
    fs::remove(out);
    const CliRun r = run_tool(args, 60);
    EXPECT_TRUE(r.code == 1 || r.code == 2) << show(args) << " exit " << r.code << "\n" << slosh::printable(r.err);
    EXPECT_TRUE(one_printable_line(r.err)) << show(args) << "\n" << slosh::printable(r.err);
    if (r.code == 1)
        EXPECT_NE(r.err.find("time limit"), std::string::npos) << r.err;
    else
        EXPECT_NE(r.err.find("rejected"), std::string::npos) << r.err;
    EXPECT_FALSE(exists(out)) << show(args);
}

}  // namespace

TEST(CliInput, OnlineThatCannotReachItsTargetFails)
{
    // 0.3 m at 1 mm/s: valid limits, but 300 s of motion.
    expect_online_fails({"--vmax", "1e-3"});
    // The tick refuses this one (the configuration check lets it through).
    const std::string out = tmp("jerk.csv");
    expect_refused({"online", "--to", "0.3,0,0", "--jmax", "1e-12", "--out", out}, 2, "rejected", out);
}

// Limits whose FIR stage lengths are far beyond any buffer (h/v = 3e8 s):
// setpoint validation in the firmware must reject them before the stage
// lengths are cast to integers (the sanitizer build flags that cast otherwise).
TEST(CliInput, OnlineLimitsBeyondThePlannerBuffersFail)
{
    expect_online_fails({"--vmax", "1e-9"});
    expect_online_fails({"--rotate", "90", "--wmax", "1e-12"});
}

TEST(CliInput, ScenarioRunnerReportsUnfinishedAndRejected)
{
    slosh_ctrl_config cfg;
    slosh_container water;
    slosh_container_water(&water, 0.049, 0.078);
    slosh_ctrl_config_default(&cfg, &water);
    slosh_setpoint sp{};
    sp.target[0] = 0.3;
    sp.lin = cfg.lin;
    sp.rot = cfg.rot;
    sp.tilt = 1;
    // A normal move, cut at 0.2 s.
    slosh::CommandedRun run = slosh::run_scenario(cfg, {{0, sp}}, 0.5, slosh::ClockMode::Simulated, 0.2);
    EXPECT_FALSE(run.finished);
    EXPECT_EQ(run.rejected, 0);
    run = slosh::run_scenario(cfg, {{0, sp}}, 0.5, slosh::ClockMode::Simulated, 30);
    EXPECT_TRUE(run.finished);
    EXPECT_EQ(run.reject_status, SLOSH_OK);
    sp.lin.jerk = 1e-12;
    run = slosh::run_scenario(cfg, {{0, sp}}, 0.5, slosh::ClockMode::Simulated, 30);
    EXPECT_GT(run.rejected, 0);
    EXPECT_NE(run.reject_status, SLOSH_OK);
}

// ---------------------------------------------------------------------------
// Malformed bytes and options.

TEST(CliInput, InputFilesMustBeRegularAndBounded)
{
    const std::string out = tmp("files.csv");
    expect_refused({"estimate", "--motion", dir(), "--out", out}, 2, "is a directory", out);
    expect_refused({"estimate", "--motion", "/dev/zero", "--out", out}, 2, "not a regular file", out, 5);
    const std::string fifo = tmp("fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    expect_refused({"estimate", "--motion", fifo, "--out", out}, 2, "not a regular file", out, 5);
    // A sparse file just above the size limit.
    const std::string big = tmp("big.csv");
    {
        std::ofstream f(big, std::ios::binary);
        f << kHeader;
    }
    fs::resize_file(big, slosh::kMaxInputBytes + 1);
    expect_refused({"estimate", "--motion", big, "--out", out}, 2, "too large", out, 10);
    fs::remove(big);
}

TEST(CliInput, CsvBytesBomNulAndSubnormals)
{
    const std::string out = tmp("bytes.csv");
    const std::string bom = tmp("bom.csv");
    write(bom, "\xEF\xBB\xBF" + two_rows("0.01"));
    CliRun r = run_tool({"estimate", "--motion", bom, "--out", out});
    EXPECT_EQ(r.code, 0) << r.err;

    const std::string nul = tmp("nul.csv");
    write(nul, kHeader + kRow0 + bytes("0.01,1\0" "5,0,0,0,0,0,0,0,0,0,0,0\n"));
    expect_refused({"estimate", "--motion", nul, "--out", out}, 2, "'1\\x005'", out);

    const std::string sub = tmp("sub.csv");
    write(sub, kHeader + kRow0 + "0.01,4.9e-324,0,0,0,0,0,2.2e-310,0,0,0,0,0\n");
    r = run_tool({"estimate", "--motion", sub, "--out", out});
    EXPECT_EQ(r.code, 0) << r.err;

    const std::string huge = tmp("huge.csv");
    write(huge, kHeader + kRow0 + "0.01,1e999,0,0,0,0,0,0,0,0,0,0,0\n");
    expect_refused({"estimate", "--motion", huge, "--out", out}, 2, "out of range", out);
    // Options: a subnormal is a finite number, an overflow is out of range.
    r = run_tool({"online", "--to", "0.1,0,0", "--rotate", "1e-310", "--out", out});
    EXPECT_EQ(r.code, 0) << r.err;
    expect_refused({"online", "--to", "0.1,0,0", "--rotate", "1e999", "--out", out}, 2, "out of range", out);
}

TEST(CliInput, CommaListsRefuseEmptyElements)
{
    const std::string out = tmp("list.csv");
    for (const char *to : {"0.3,0,0,", ",0.3,0,0", "0.3,,0", "0.3,0,", "0.3,0", "0.3,0,0,0", "", ","})
        expect_refused({"online", "--to", to, "--out", out}, 2, "--to", out);
    expect_refused({"online", "--to", "0.1,0,0", "--from", "0,0,0,", "--out", out}, 2, "--from", out);
}

TEST(CliInput, ControlBytesAreEscapedInMessages)
{
    const std::string out = tmp("ctl.csv");
    expect_refused({"estimate", "--path", "Sg", "--model", "pm\x1b[2Jd", "--out", out}, 2, "pm\\x1b[2Jd", out);
    expect_refused({"estimate", "--path", "S\ng", "--out", out}, 2, "S\\x0ag", out);
    expect_refused({"estimate", "--path", "Sg", "--fo\x07o", "1", "--out", out}, 2, "fo\\x07o", out);
    expect_refused({"estimate", "--motion", "/nonexistent/a\rb\x7f\xff.csv", "--out", out}, 2, "a\\x0db\\x7f\\xff",
                   out);
    expect_refused({"online", "--to", "0.1\t,0,0", "--out", out}, 2, "0.1\\x09", out);
    const std::string hdr = tmp("hdr.csv");
    write(hdr, "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta,\x1b]0;x\x07,\x1b]0;x\x07\n" + kRow0);
    expect_refused({"estimate", "--motion", hdr, "--out", out}, 2, "duplicated column '\\x1b]0;x\\x07'", out);
    write(hdr, "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n0,0,0,0,0,0,0,0,0,0,0,0,\x1b[31m\n");
    expect_refused({"estimate", "--motion", hdr, "--out", out}, 2, "\\x1b[31m", out);
    const CliRun r = run_tool({"frob\x1bnicate"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("frob\\x1bnicate"), std::string::npos) << slosh::printable(r.err);
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
}

TEST(CliInput, PathOptionsThePathDoesNotUseAreRefused)
{
    const std::string out = tmp("path.csv");
    expect_refused({"estimate", "--path", "Sg", "--path-a", "0.3", "--out", out}, 2, "--path-a", out);
    expect_refused({"estimate", "--path", "Sc", "--path-a", "0.3", "--out", out}, 2, "Sc", out);
    expect_refused({"estimate", "--path", "Se", "--path-d", "0.2", "--out", out}, 2, "--path-d", out);
    expect_refused({"estimate", "--path", "Sg", "--path-tilt-deg", "20", "--out", out}, 2, "--path-tilt-deg", out);
    expect_refused({"estimate", "--path", "Se", "--path-tilt-deg", "20", "--out", out}, 2, "Se", out);
    expect_refused({"estimate", "--path", "Sg", "--smooth-window", "0.01", "--out", out}, 2, "--smooth-window", out);
    for (const std::vector<std::string> &ok : {std::vector<std::string>{"--path", "Se", "--path-a", "0.4"},
                                              {"--path", "Te", "--path-tilt-deg", "20", "--path-b", "1.2"},
                                              {"--path", "Tg", "--path-d", "0.25"},
                                              {"--path", "Sc", "--path-b", "1.5", "--path-d", "0.2"}}) {
        std::vector<std::string> args = {"estimate", "--out", out};
        args.insert(args.end(), ok.begin(), ok.end());
        const CliRun r = run_tool(args);
        EXPECT_EQ(r.code, 0) << show(args) << "\n" << r.err;
    }
}

TEST(CliInput, JsonNeverHoldsNonFiniteNumbers)
{
    const CliRun r = run_tool({"params", "--radius", "1e300", "--height", "1e300", "--json"});
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
    EXPECT_TRUE(one_printable_line(r.err)) << r.err;
}

TEST(TextEscape, EscapesEveryNonPrintableByte)
{
    EXPECT_EQ(slosh::printable("plain text, 1.5 m/s^2 [ok]"), "plain text, 1.5 m/s^2 [ok]");
    EXPECT_EQ(slosh::printable(bytes("a\0b")), "a\\x00b");
    EXPECT_EQ(slosh::printable("\x1b[2J\n\r\t\x7f\x80\xff"), "\\x1b[2J\\x0a\\x0d\\x09\\x7f\\x80\\xff");
    EXPECT_EQ(slosh::printable(slosh::printable("\x01")), "\\x01");  // idempotent
}
