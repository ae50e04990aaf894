// Robustness of the `slosh` tool against hostile file names, a target that
// never answers, signals and failing runs: every command ends within a bounded
// time with the documented exit code, runs nothing it was not asked to, and
// leaves no partial output, temporary file or process behind.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "plot.hpp"

extern char **environ;

namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string &p)
{
    std::ifstream f(p, std::ios::binary);
    std::ostringstream os;
    os << f.rdbuf();
    return os.str();
}

void write(const std::string &path, const std::string &text) { std::ofstream(path, std::ios::binary) << text; }

bool exists(const std::string &p)
{
    struct stat st;
    return ::lstat(p.c_str(), &st) == 0;
}

// Running (not gone, not a zombie waiting for a parent that does not reap).
bool alive(pid_t pid)
{
    if (pid <= 0 || (::kill(pid, 0) != 0 && errno == ESRCH)) return false;
    const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
    const size_t paren = stat.rfind(')');
    return paren == std::string::npos || paren + 2 >= stat.size() || stat[paren + 2] != 'Z';
}

// A private folder per test, removed with everything in it.
struct Scratch {
    std::string dir;
    Scratch()
    {
        std::string t = ::testing::TempDir() + "/slosh_robust_XXXXXX";
        if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp");
        dir = t;
    }
    ~Scratch()
    {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    std::string operator()(const std::string &name) const { return dir + "/" + name; }
};

// The names in a folder (empty if it does not exist).
std::set<std::string> listing(const std::string &dir)
{
    std::set<std::string> names;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(dir, ec)) names.insert(e.path().filename().string());
    return names;
}

// Processes a test must end on every path: killed by pid when the guard goes.
struct PidGuard {
    std::vector<pid_t> pids;
    ~PidGuard()
    {
        for (pid_t p : pids)
            if (p > 0) ::kill(p, SIGKILL);
    }
};

struct CliRun {
    int code = -1;    // exit code, -1 if ended by a signal
    int signal = 0;   // the signal that ended it
    bool timed_out = false;
    double seconds = 0;
    std::string out, err;
};

// Runs the tool with argv (no shell), extra environment entries and a hard
// time limit; a run over the limit is killed by its pid. `on_start` is called
// with the pid while it runs (e.g. to send it a signal).
template <class OnStart>
CliRun run_cli(const Scratch &s, const std::vector<std::string> &args, const std::vector<std::string> &env,
               double limit, OnStart on_start)
{
    std::vector<std::string> a = {SLOSH_CLI_PATH};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char *> argv;
    for (auto &x : a) argv.push_back(x.data());
    argv.push_back(nullptr);
    std::vector<std::string> e;
    for (char **p = environ; *p; ++p) {
        const std::string v = *p;
        bool replaced = false;
        for (const auto &x : env)
            if (v.substr(0, v.find('=') + 1) == x.substr(0, x.find('=') + 1)) replaced = true;
        if (!replaced) e.push_back(v);
    }
    e.insert(e.end(), env.begin(), env.end());
    std::vector<char *> envp;
    for (auto &x : e) envp.push_back(x.data());
    envp.push_back(nullptr);
    const std::string o = s("cli.stdout"), er = s("cli.stderr");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, o.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&fa, 2, er.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addchdir_np(&fa, s.dir.c_str());
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    CliRun r;
    if (rc != 0) return r;
    PidGuard guard{{pid}};
    const auto t0 = std::chrono::steady_clock::now();
    int status = 0;
    bool started = false;
    for (;;) {
        const pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (r.seconds > limit) {
            r.timed_out = true;
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            break;
        }
        if (!started) started = on_start(pid);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    guard.pids.clear();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = slurp(o);
    r.err = slurp(er);
    ::unlink(o.c_str());
    ::unlink(er.c_str());
    return r;
}

CliRun run_cli(const Scratch &s, const std::vector<std::string> &args, const std::vector<std::string> &env = {},
               double limit = 60)
{
    return run_cli(s, args, env, limit, [](pid_t) { return true; });
}

void expect_one_line(const CliRun &r)
{
    EXPECT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one-line message expected:\n" << r.err;
}

// An executable shell script.
void script(const std::string &path, const std::string &body)
{
    write(path, "#!/bin/sh\n" + body);
    ::chmod(path.c_str(), 0700);
}

// The smallest file that passes for a Cortex-M executable: an ELF32
// little-endian ARM header and one program header.
std::string tiny_arm_elf()
{
    std::string b(52 + 32, '\0');
    const unsigned char ident[] = {0x7f, 'E', 'L', 'F', 1, 1, 1};
    std::memcpy(&b[0], ident, sizeof ident);
    auto put16 = [&](size_t at, unsigned v) { b[at] = char(v & 0xff), b[at + 1] = char(v >> 8); };
    auto put32 = [&](size_t at, unsigned v) { put16(at, v & 0xffff), put16(at + 2, v >> 16); };
    put16(16, 2);   // ET_EXEC
    put16(18, 40);  // EM_ARM
    put32(20, 1);   // EV_CURRENT
    put32(28, 52);  // e_phoff
    put16(40, 52);  // e_ehsize
    put16(42, 32);  // e_phentsize
    put16(44, 1);   // e_phnum
    return b;
}

pid_t read_pid(const std::string &path)
{
    std::ifstream f(path);
    long p = -1;
    f >> p;
    return static_cast<pid_t>(p);
}

// A fake qemu-system-arm that records its pid, then runs `rest`.
std::string fake_qemu(const Scratch &s, const std::string &rest)
{
    const std::string q = s("qemu-system-arm");
    script(q, "echo $$ > " + s("qemu.pid") + "\n" + rest);
    return q;
}

const char *const kMotion = "t,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta\n"
                            "0,0,0,0,0,0,0,0,0,0,0,0,0\n0.001,0,0,0,0,0,0,0.1,0,0,0,0,0\n"
                            "0.002,0,0,0,0,0,0,0,0,0,0,0,0\n";

// `slosh pil` against the fake QEMU `body`: exit 1 within 5 s with one line
// naming `fragment`, QEMU ended, no temporary folder left.
void expect_pil_failure(const Scratch &s, const std::string &body, const std::vector<std::string> &extra,
                        const std::string &fragment)
{
    const std::string q = fake_qemu(s, body);
    PidGuard g;
    std::vector<std::string> args = {"pil", "--elf", s("image.elf"), "--qemu", q};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliRun r = run_cli(s, args, {"TMPDIR=" + s("tmp")}, 15);
    g.pids.push_back(read_pid(s("qemu.pid")));
    EXPECT_FALSE(r.timed_out) << body;
    EXPECT_LT(r.seconds, 5.0) << body;
    EXPECT_EQ(r.code, 1) << body << "\n" << r.err;
    expect_one_line(r);
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_FALSE(alive(g.pids[0])) << "QEMU still running";
    EXPECT_TRUE(listing(s("tmp")).empty()) << "temporary folder left behind";
    ::unlink(s("qemu.pid").c_str());
}

}  // namespace

// ---- slosh pil: bad images and a target that dies or never answers ----

TEST(CliRobustness, PilRefusesAMissingOrInvalidImageQuickly)
{
    Scratch s;
    fs::create_directory(s("tmp"));
    const std::string q = fake_qemu(s, "exit 0\n");
    write(s("text.elf"), "this is not an executable\n");
    const std::vector<std::string> bad = {s("missing.elf"), s("text.elf"), SLOSH_CLI_PATH /* a host ELF */, s("tmp")};
    for (const auto &elf : bad) {
        const CliRun r = run_cli(s, {"pil", "--elf", elf, "--qemu", q, "--ticks", "10"}, {"TMPDIR=" + s("tmp")}, 10);
        EXPECT_FALSE(r.timed_out) << elf;
        EXPECT_EQ(r.code, 2) << elf << "\n" << r.err;
        expect_one_line(r);
        EXPECT_NE(r.err.find("--elf"), std::string::npos) << r.err;
        EXPECT_FALSE(exists(s("qemu.pid"))) << "QEMU started for a bad image: " << elf;
        EXPECT_TRUE(listing(s("tmp")).empty()) << "temporary folder left behind";
    }
}

TEST(CliRobustness, PilFailsWhenQemuExitsEarly)
{
    Scratch s;
    fs::create_directory(s("tmp"));
    write(s("image.elf"), tiny_arm_elf());
    // QEMU refusing the image, and QEMU dying after the first slot.
    const std::vector<std::string> bodies = {
        "echo 'qemu-system-arm: could not load kernel' >&2\nexit 1\n",
        "exec 3<pil_in 4>pil_out\nhead -c 80 <&3 >/dev/null\nexit 3\n",
    };
    for (const auto &body : bodies)
        expect_pil_failure(s, body, {"--ticks", "50"}, "exit");
}

TEST(CliRobustness, PilTimesOutWhenTheTargetNeverAnswers)
{
    Scratch s;
    fs::create_directory(s("tmp"));
    write(s("image.elf"), tiny_arm_elf());
    // Never opens the link, and opens it but never answers.
    for (const std::string body : {"exec sleep 60\n", "exec 3<pil_in 4>pil_out\nexec sleep 60\n"})
        expect_pil_failure(s, body, {"--timeout", "1"}, "1 s");
}

TEST(CliRobustness, PilCleansUpOnSigterm)
{
    Scratch s;
    fs::create_directory(s("tmp"));
    write(s("image.elf"), tiny_arm_elf());
    const std::string q = fake_qemu(s, "exec sleep 60\n");
    PidGuard g;
    const CliRun r = run_cli(s, {"pil", "--elf", s("image.elf"), "--qemu", q}, {"TMPDIR=" + s("tmp")}, 15,
                             [&](pid_t pid) {
                                 if (!exists(s("qemu.pid"))) return false;
                                 std::this_thread::sleep_for(std::chrono::milliseconds(200));
                                 ::kill(pid, SIGTERM);
                                 return true;
                             });
    g.pids.push_back(read_pid(s("qemu.pid")));
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.signal, SIGTERM) << "exit code " << r.code << "\n" << r.err;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // init reaps the killed child
    EXPECT_FALSE(alive(g.pids[0])) << "QEMU still running";
    EXPECT_TRUE(listing(s("tmp")).empty()) << "temporary folder left behind";
}

// ---- gnuplot: names, titles and labels are data, never commands ----

TEST(CliRobustness, PlotTitlesAndLabelsCannotRunCommands)
{
    Scratch s;
    const std::string mark = s("INJECTED");
    const std::string evil = "x'\nsystem \"touch " + mark + "\"\nset title '`touch " + mark + "`";
    slosh::PlotSpec p;
    p.title = evil;
    p.xlabel = evil;
    p.ylabel = "y\r\nsystem \"touch " + mark + "\" #";
    p.series.push_back({evil, {0, 1, 2}, {0, 1, 0}, "lines"});
    p.series.push_back({"'\nsystem \"touch " + mark + "\"\n", {0, 1, 2}, {1, 0, 1}, "lines"});
    fs::create_directory(s("out"));
    slosh::plot_png(s("out/p.png"), p);
    EXPECT_FALSE(exists(mark)) << "a title or label ran a command";
    EXPECT_EQ(slurp(s("out/p.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(listing(s("out")), std::set<std::string>{"p.png"});
}

TEST(CliRobustness, NamesWithControlCharactersAreRefused)
{
    Scratch s;
    // The tool runs in s.dir, so a command that gets through creates s.dir/INJECTED.
    const std::string mark = s("INJECTED");
    const std::string evil = "\nsystem \"touch INJECTED\"\n";
    // A --plot path, a --motion file and a validation run folder whose names break a gnuplot line.
    write(s("m" + evil + ".csv"), kMotion);
    const std::string src = std::string(SLOSH_TEST_DATA_DIR) + "/validation/LE_2D_0m_5s_900deg";
    fs::create_directories(s("data/r" + evil + "x"));
    for (const char *f : {"meta.json", "motion.csv", "measured.csv"})
        fs::copy_file(src + "/" + f, s("data/r" + evil + "x/") + f);
    fs::create_directory(s("out"));
    const std::vector<std::vector<std::string>> cases = {
        {"estimate", "--path", "Se", "--out", s("out/a.csv"), "--plot", s("out/p" + evil + ".png")},
        {"estimate", "--motion", s("m" + evil + ".csv"), "--out", s("out/a.csv"), "--plot", s("out/a.png")},
        {"estimate", "--path", "Se", "--out", s("out/a" + evil + ".csv")},
        {"validate", "--data", s("data"), "--modes", "1", "--plot-dir", s("out/plots")},
        {"online", "--to", "0.1,0,0", "--out", s("out/a.csv"), "--plot", s("out/\t.png")},
    };
    for (const auto &c : cases) {
        const CliRun r = run_cli(s, c);
        EXPECT_EQ(r.code, 2) << c[0] << " " << c[1] << "\n" << r.err;
        expect_one_line(r);
        EXPECT_NE(r.err.find("control character"), std::string::npos) << r.err;
        EXPECT_FALSE(exists(mark)) << "a file name ran a command: " << c[0] << " " << c[1];
        EXPECT_TRUE(listing(s("out")).empty()) << "output written: " << c[0] << " " << c[1];
        ::unlink(mark.c_str());
    }
}

// ---- outputs: all or nothing, never over an input or through a link ----

TEST(CliRobustness, NoPlotIsLeftWhenTheCsvCannotBeWritten)
{
    Scratch s;
    fs::create_directories(s("out/csv_is_a_folder"));
    const CliRun r = run_cli(s, {"estimate", "--path", "Se", "--out", s("out/csv_is_a_folder"), "--plot", s("out/p.png")});
    EXPECT_EQ(r.code, 2) << r.err;
    expect_one_line(r);
    EXPECT_EQ(listing(s("out")), std::set<std::string>{"csv_is_a_folder"});
    EXPECT_TRUE(listing(s("out/csv_is_a_folder")).empty());
}

TEST(CliRobustness, AnOutputThatIsAnInputIsRefused)
{
    Scratch s;
    write(s("m.csv"), kMotion);
    ::link(s("m.csv").c_str(), s("hard.csv").c_str());
    fs::create_directory(s("sub"));
    for (const std::string &out : std::vector<std::string>{s("m.csv"), s("sub/../m.csv"), s("hard.csv"), "m.csv", "./m.csv"}) {
        for (const std::string opt : {"--out", "--plot"}) {
            std::vector<std::string> args = {"estimate", "--motion", s("m.csv"), "--rest", "0"};
            if (opt == "--plot") args.insert(args.end(), {"--out", s("e.csv")});
            args.insert(args.end(), {opt, out});
            const CliRun r = run_cli(s, args);
            EXPECT_EQ(r.code, 2) << opt << " " << out << "\n" << r.err;
            expect_one_line(r);
            EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
            EXPECT_EQ(slurp(s("m.csv")), kMotion) << "input overwritten by " << opt << " " << out;
            EXPECT_FALSE(exists(s("e.csv")));
        }
    }
    // Two outputs of one command on the same file.
    const CliRun r = run_cli(s, {"estimate", "--path", "Se", "--out", s("x.png"), "--plot", s("sub/../x.png")});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(exists(s("x.png")));
}

TEST(CliRobustness, ASymlinkedOutputIsRefusedAndKept)
{
    Scratch s;
    write(s("target.csv"), "keep\n");
    ::symlink(s("target.csv").c_str(), s("link.csv").c_str());
    ::symlink(s("nowhere.csv").c_str(), s("dangling.csv").c_str());
    for (const std::string link : {"link.csv", "dangling.csv"}) {
        const CliRun r = run_cli(s, {"estimate", "--path", "Se", "--out", s(link)});
        EXPECT_EQ(r.code, 2) << link << "\n" << r.err;
        expect_one_line(r);
        EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
        struct stat st;
        ASSERT_EQ(::lstat(s(link).c_str(), &st), 0);
        EXPECT_TRUE(S_ISLNK(st.st_mode)) << link << " replaced";
    }
    EXPECT_EQ(slurp(s("target.csv")), "keep\n");
    EXPECT_FALSE(exists(s("nowhere.csv")));
    EXPECT_EQ(listing(s.dir), (std::set<std::string>{"target.csv", "link.csv", "dangling.csv"}));
}

TEST(CliRobustness, LongOutputNamesWork)
{
    Scratch s;
    const std::string name(255 - 4, 'n');
    const CliRun r = run_cli(s, {"online", "--to", "0.1,0,0", "--rest", "0", "--out", s(name + ".csv")});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(slurp(s(name + ".csv")).find("eta_pmd"), std::string::npos);
    EXPECT_EQ(listing(s.dir), std::set<std::string>{name + ".csv"});
}

TEST(CliRobustness, InterruptLeavesNoTemporaryFiles)
{
    Scratch s;
    fs::create_directories(s("bin"));
    fs::create_directories(s("tmp"));
    fs::create_directories(s("out"));
    // A gnuplot that hangs: the CSV is staged when the signal comes.
    script(s("bin/gnuplot"), "echo $$ > " + s("gnuplot.pid") + "\nexec sleep 60\n");
    const std::string path = "PATH=" + s("bin") + ":" + std::getenv("PATH");
    for (int sig : {SIGINT, SIGTERM}) {
        PidGuard g;
        const CliRun r = run_cli(s, {"estimate", "--path", "Se", "--out", s("out/a.csv"), "--plot", s("out/a.png")},
                                 {path, "TMPDIR=" + s("tmp")}, 20, [&](pid_t pid) {
                                     if (!exists(s("gnuplot.pid"))) return false;
                                     ::kill(pid, sig);
                                     return true;
                                 });
        g.pids.push_back(read_pid(s("gnuplot.pid")));
        EXPECT_FALSE(r.timed_out);
        EXPECT_EQ(r.signal, sig) << "exit code " << r.code << "\n" << r.err;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        EXPECT_FALSE(alive(g.pids[0])) << "gnuplot still running";
        EXPECT_TRUE(listing(s("out")).empty()) << "left behind: " << *listing(s("out")).begin();
        EXPECT_TRUE(listing(s("tmp")).empty()) << "temporary folder left behind";
        ::unlink(s("gnuplot.pid").c_str());
    }
}

TEST(CliRobustness, ValidatePlotsAreWrittenTogetherOrNotAtAll)
{
    Scratch s;
    const std::string src = std::string(SLOSH_TEST_DATA_DIR) + "/validation/";
    for (const char *run : {"a", "b"}) {
        fs::create_directories(s("data/") + run);
        for (const char *f : {"meta.json", "motion.csv", "measured.csv"})
            fs::copy_file(src + "LE_2D_0m_5s_900deg/" + f, s("data/") + run + "/" + f);
    }
    const std::vector<std::string> cmd = {"validate", "--data", s("data"), "--modes", "1", "--plot-dir", s("plots"),
                                          "--json", s("v.json")};
    // A failing run (b's measured heights are broken) writes nothing, not even the folder.
    write(s("data/b/measured.csv"), "t,eta\n0,zero\n");
    CliRun r = run_cli(s, cmd);
    EXPECT_EQ(r.code, 2) << r.err;
    expect_one_line(r);
    EXPECT_FALSE(exists(s("plots")));
    EXPECT_FALSE(exists(s("v.json")));
    // A good run writes both plots; a later failing one leaves exactly them.
    fs::copy_file(src + "LE_2D_0m_5s_900deg/measured.csv", s("data/b/measured.csv"), fs::copy_options::overwrite_existing);
    r = run_cli(s, cmd);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::set<std::string> plots = listing(s("plots"));
    ASSERT_EQ(plots.size(), 2u);
    std::vector<std::string> before;
    for (const auto &p : plots) before.push_back(slurp(s("plots/") + p));
    const std::string json = slurp(s("v.json"));
    fs::copy_file(src + "LE_2D_0m_4.8s_900deg/meta.json", s("data/a/meta.json"), fs::copy_options::overwrite_existing);
    write(s("data/b/measured.csv"), "t,eta\n0,zero\n");
    r = run_cli(s, cmd);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(listing(s("plots")), plots);
    size_t i = 0;
    for (const auto &p : plots) EXPECT_EQ(slurp(s("plots/") + p), before[i++]) << p << " replaced by a failed run";
    EXPECT_EQ(slurp(s("v.json")), json);
}
