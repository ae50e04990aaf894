// test_hil_serial.cpp - the target transports of the HIL and PIL bridges:
// the serial transport against a pseudo-terminal pair (the kernel's tty
// layer, as a USB serial adapter presents it), the PIL's FIFO pair, and
// slosh-hil-bridge's refusal of a port where no board of its protocol
// answers. The test plays the board on the pty's master side.
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "slosh/slosh_hil_status.h"
#include "slosh/slosh_link.h"
#include "slosh/slosh_link_bytes.h"
#include "target_link.hpp"
#include "temp_dir.hpp"

using namespace slosh;

namespace {

// A pty pair: the master is the board's end, the slave the device the host opens.
struct PtyPair {
    int master = -1;
    std::string slave;
    PtyPair()
    {
        master = ::posix_openpt(O_RDWR | O_NOCTTY);
        if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return;
        slave = ::ptsname(master);
        termios t{};
        ::tcgetattr(master, &t);
        ::cfmakeraw(&t);  // the board's end passes bytes as they are
        ::tcsetattr(master, TCSANOW, &t);
    }
    ~PtyPair()
    {
        if (master >= 0) ::close(master);
    }
};

// Reads n bytes from fd (or the link) within `seconds`.
std::vector<uint8_t> read_fd_bytes(int fd, size_t n, double seconds)
{
    std::vector<uint8_t> got;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (got.size() < n && std::chrono::steady_clock::now() < end) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 10) <= 0) continue;
        uint8_t buf[512];
        const ssize_t r = ::read(fd, buf, sizeof buf);
        if (r > 0) got.insert(got.end(), buf, buf + r);
    }
    return got;
}

std::vector<uint8_t> read_link_bytes(TargetLink &link, size_t n, double seconds)
{
    std::vector<uint8_t> got;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (got.size() < n && std::chrono::steady_clock::now() < end) {
        pollfd p{link.read_fd(), POLLIN, 0};
        if (::poll(&p, 1, 10) <= 0) continue;
        uint8_t buf[512];
        const size_t r = link.read_some(buf, sizeof buf);
        got.insert(got.end(), buf, buf + r);
    }
    return got;
}

void write_fd_all(int fd, const uint8_t *p, size_t n)
{
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0 && errno == EINTR) continue;
        ASSERT_GT(w, 0) << std::strerror(errno);
        p += w;
        n -= static_cast<size_t>(w);
    }
}

// Every byte value, several times, in a shuffled order: what a cooked tty
// would change (CR/LF mapping, echo, ^C/^S/^Q, erase and kill characters,
// line buffering) shows as a difference.
std::vector<uint8_t> every_byte(unsigned seed)
{
    std::vector<uint8_t> v;
    for (int k = 0; k < 4; ++k)
        for (int b = 0; b < 256; ++b) v.push_back(static_cast<uint8_t>(b));
    std::mt19937 rng(seed);
    std::shuffle(v.begin(), v.end(), rng);
    return v;
}

TEST(HilSerial, RawModeCarriesEveryByteBothWays)
{
    PtyPair pty;
    ASSERT_FALSE(pty.slave.empty()) << "no pseudo-terminal";
    std::unique_ptr<TargetLink> link = open_serial_link(pty.slave, 921600);
    ASSERT_TRUE(link->is_open());

    const std::vector<uint8_t> down = every_byte(1);  // board -> host
    write_fd_all(pty.master, down.data(), down.size());
    EXPECT_EQ(read_link_bytes(*link, down.size(), 5.0), down);

    const std::vector<uint8_t> up = every_byte(2);  // host -> board
    link->write_all(up.data(), up.size(), 5.0);
    EXPECT_EQ(read_fd_bytes(pty.master, up.size(), 5.0), up);
    // Nothing echoed back to the host.
    pollfd p{link->read_fd(), POLLIN, 0};
    EXPECT_EQ(::poll(&p, 1, 50), 0);
}

TEST(HilSerial, FramesCrossThePtyInArbitraryChunks)
{
    PtyPair pty;
    ASSERT_FALSE(pty.slave.empty());
    std::unique_ptr<TargetLink> link = open_serial_link(pty.slave, 115200);
    std::mt19937 rng(7);
    std::vector<slosh_link_frame> sent;
    std::vector<uint8_t> stream;
    for (int i = 0; i < 200; ++i) {
        slosh_link_frame f;
        std::memset(&f, 0, sizeof f);
        f.type = SLOSH_LINK_STATUS_REQUEST;
        f.seq = static_cast<uint16_t>(i);
        f.len = SLOSH_HIL_REQUEST_SIZE;
        slosh_link_put_u32(f.payload, static_cast<uint32_t>(rng()));
        uint8_t b[SLOSH_LINK_MAX_FRAME];
        const size_t n = slosh_link_encode(&f, b, sizeof b);
        ASSERT_GT(n, 0u);
        stream.insert(stream.end(), b, b + n);
        sent.push_back(f);
    }
    // Written in chunks of 1 to 64 bytes, as a UART's FIFO delivers them.
    for (size_t at = 0; at < stream.size();) {
        const size_t n = std::min(stream.size() - at, static_cast<size_t>(1 + rng() % 64));
        write_fd_all(pty.master, stream.data() + at, n);
        at += n;
    }
    const std::vector<uint8_t> got = read_link_bytes(*link, stream.size(), 5.0);
    slosh_link_parser parser;
    slosh_link_parser_init(&parser);
    std::vector<slosh_link_frame> back;
    for (uint8_t b : got) {
        slosh_link_parser_push(&parser, b);
        slosh_link_frame f;
        while (slosh_link_parser_next(&parser, &f)) back.push_back(f);
    }
    ASSERT_EQ(back.size(), sent.size());
    for (size_t i = 0; i < sent.size(); ++i) {
        EXPECT_EQ(back[i].seq, sent[i].seq);
        EXPECT_EQ(std::memcmp(back[i].payload, sent[i].payload, SLOSH_HIL_REQUEST_SIZE), 0);
    }
    EXPECT_EQ(parser.stats.bad_crc + parser.stats.truncated + parser.stats.gaps, 0u);
}

// The PIL's FIFO pair through the same interface: opened in the image's
// order once the target reads, bytes both ways, and a wait check that ends
// the waits (the PIL's "QEMU still runs").
TEST(TargetLinkFifo, OpensWhenTheTargetReadsAndCarriesBytesBothWays)
{
    TempDir dir("slosh_fifo_");
    const std::string in = dir.file("pil_in"), out = dir.file("pil_out");
    ASSERT_EQ(::mkfifo(in.c_str(), 0600), 0);
    ASSERT_EQ(::mkfifo(out.c_str(), 0600), 0);
    std::thread target([&] {  // the image: opens pil_in, then pil_out, echoes 64 bytes reversed
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const int r = ::open(in.c_str(), O_RDONLY);
        const int w = ::open(out.c_str(), O_WRONLY);
        std::vector<uint8_t> b(64);
        size_t got = 0;
        while (got < b.size()) {
            const ssize_t n = ::read(r, b.data() + got, b.size() - got);
            if (n <= 0) break;
            got += static_cast<size_t>(n);
        }
        std::reverse(b.begin(), b.end());
        if (::write(w, b.data(), b.size()) != 64) ADD_FAILURE() << "echo";
        ::close(w);
        ::close(r);
    });
    int checks = 0;
    std::unique_ptr<TargetLink> link = open_fifo_link(in, out, 5.0, [&] { ++checks; });
    EXPECT_GT(checks, 0) << "the open waited for the target without calling the check";
    std::vector<uint8_t> b(64);
    for (size_t i = 0; i < b.size(); ++i) b[i] = static_cast<uint8_t>(i * 7);
    link->write_all(b.data(), b.size(), 5.0);
    std::vector<uint8_t> back(64);
    link->read_exact(back.data(), back.size(), 5.0);
    target.join();
    std::reverse(back.begin(), back.end());
    EXPECT_EQ(back, b);
    // The target closed its end: the next read reports a broken link.
    uint8_t one;
    EXPECT_THROW(link->read_exact(&one, 1, 1.0), std::runtime_error);
}

TEST(TargetLinkFifo, TheWaitCheckEndsAWaitAndTimeoutsAreReported)
{
    TempDir dir("slosh_fifo_");
    const std::string in = dir.file("pil_in"), out = dir.file("pil_out");
    ASSERT_EQ(::mkfifo(in.c_str(), 0600), 0);
    ASSERT_EQ(::mkfifo(out.c_str(), 0600), 0);
    // Nobody reads: the open waits; the check's exception ends it.
    int calls = 0;
    try {
        open_fifo_link(in, out, 30.0, [&] {
            if (++calls == 3) throw std::runtime_error("target ended");
        });
        ADD_FAILURE() << "opened without a reader";
    } catch (const std::runtime_error &e) {
        EXPECT_STREQ(e.what(), "target ended");
    }
    // Nobody at all within the timeout.
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW(open_fifo_link(in, out, 0.3), std::runtime_error);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

// The board's end: answers every STATUS_REQUEST with a STATUS frame of
// `words` words whose second word is `version` (24 words: the frame of the
// images from before versioning), until stopped.
class FakeBoard {
public:
    FakeBoard(int fd, uint32_t words, uint32_t version) : fd_(fd), words_(words), version_(version)
    {
        thread_ = std::thread([this] { run(); });
    }
    ~FakeBoard()
    {
        stop_ = true;
        thread_.join();
    }
    int answered() const { return answered_; }

private:
    void run()
    {
        slosh_link_parser p;
        slosh_link_parser_init(&p);
        uint16_t seq = 0;
        while (!stop_) {
            pollfd q{fd_, POLLIN, 0};
            if (::poll(&q, 1, 10) <= 0) continue;
            uint8_t buf[256];
            const ssize_t r = ::read(fd_, buf, sizeof buf);
            if (r <= 0) continue;
            for (ssize_t i = 0; i < r; ++i) slosh_link_parser_push(&p, buf[i]);
            slosh_link_frame f;
            while (slosh_link_parser_next(&p, &f)) {
                if (f.type != SLOSH_LINK_STATUS_REQUEST) continue;
                slosh_link_frame s;
                std::memset(&s, 0, sizeof s);
                s.type = SLOSH_LINK_STATUS;
                s.seq = seq++;
                s.len = static_cast<uint8_t>(4 * words_);
                std::memcpy(s.payload, f.payload, 4);  // the token
                if (words_ != 24) slosh_link_put_u32(s.payload + 4, version_);
                uint8_t b[SLOSH_LINK_MAX_FRAME];
                const size_t n = slosh_link_encode(&s, b, sizeof b);
                if (::write(fd_, b, n) == static_cast<ssize_t>(n)) ++answered_;
            }
        }
    }
    int fd_;
    uint32_t words_, version_;
    std::atomic<bool> stop_{false};
    std::atomic<int> answered_{0};
    std::thread thread_;
};

struct BridgeRun {
    int code = -1;
    std::string log;
};

// The bridge on the pty's slave with an LCM URL where nothing listens: the
// board is probed before the simulation is contacted.
BridgeRun run_bridge(const std::string &slave, double start_timeout)
{
    TempDir dir("slosh_hil_serial_");
    const std::string log = dir.file("bridge.log");
    ChildProcess bridge({SLOSH_BRIDGE_PATH, "--url", "tcpq://127.0.0.1:1", "--port", slave, "--baud", "921600",
                         "--start-timeout-s", std::to_string(start_timeout)},
                        log);
    BridgeRun r;
    if (!bridge.wait(start_timeout + 20)) bridge.stop();
    r.code = bridge.exit_code();
    r.log = bridge.log_tail(200);
    return r;
}

TEST(HilBridge, RefusesABoardOfAnotherProtocolVersion)
{
    PtyPair pty;
    ASSERT_FALSE(pty.slave.empty());
    FakeBoard board(pty.master, SLOSH_HIL_STATUS_WORDS, SLOSH_HIL_PROTOCOL + 1);
    const BridgeRun r = run_bridge(pty.slave, 10);
    EXPECT_EQ(r.code, 2) << r.log;
    EXPECT_NE(r.log.find("speaks HIL protocol version " + std::to_string(SLOSH_HIL_PROTOCOL + 1)), std::string::npos) << r.log;
    EXPECT_GE(board.answered(), 1);
}

TEST(HilBridge, RefusesABoardFromBeforeVersioning)
{
    PtyPair pty;
    ASSERT_FALSE(pty.slave.empty());
    FakeBoard board(pty.master, 24, 0);
    const BridgeRun r = run_bridge(pty.slave, 10);
    EXPECT_EQ(r.code, 2) << r.log;
    EXPECT_NE(r.log.find("speaks HIL protocol version 1"), std::string::npos) << r.log;
}

TEST(HilBridge, RefusesAPortWhereNothingAnswers)
{
    PtyPair pty;
    ASSERT_FALSE(pty.slave.empty());
    const auto t0 = std::chrono::steady_clock::now();
    const BridgeRun r = run_bridge(pty.slave, 1.0);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 2) << r.log;
    EXPECT_NE(r.log.find("answered a status request"), std::string::npos) << r.log;
    EXPECT_LT(took, 10.0);
}

TEST(HilBridge, RefusesAPortThatIsNotThere)
{
    const BridgeRun r = run_bridge("/dev/slosh-no-such-tty", 1.0);
    EXPECT_EQ(r.code, 2) << r.log;
}

TEST(HilBridge, GoesOnToTheSimulationWhenTheBoardSpeaksItsProtocol)
{
    // The probe passes; the next step, the simulator over LCM (nothing
    // listens on the URL's port), is what fails, with its own message.
    PtyPair pty;
    ASSERT_FALSE(pty.slave.empty());
    FakeBoard board(pty.master, SLOSH_HIL_STATUS_WORDS, SLOSH_HIL_PROTOCOL);
    const BridgeRun r = run_bridge(pty.slave, 2.0);
    EXPECT_NE(r.code, 0) << r.log;
    EXPECT_EQ(r.log.find("protocol"), std::string::npos) << r.log;
    EXPECT_EQ(r.log.find("answered a status request"), std::string::npos) << r.log;
    EXPECT_NE(r.log.find("no configuration from the simulator"), std::string::npos) << r.log;
    EXPECT_GE(board.answered(), 1);
}

}  // namespace
