// test_hil_board.cpp - the HIL image itself under QEMU, over its UART with no
// simulator: the receive pacing against a burst, the TIMING frame after
// every STATUS, a law load refused once the host's commands armed the
// session, and a LAW_START's re-initialisation counted as a configuration
// step. Run by the arm-m4f preset (hil_images.cmake) with the image in
// SLOSH_HIL_ELF, inside a private network namespace; without that variable
// (the host suite) there is no image to run and the test says so.
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "lcm_relay.hpp"
#include "slosh/slosh_hil_status.h"
#include "slosh/slosh_link.h"
#include "target_link.hpp"
#include "temp_dir.hpp"

using namespace slosh;

namespace {

// The bytes the board's UART takes per period (twice a 921 600-baud line's millisecond).
constexpr uint32_t kRxBudget = SLOSH_HIL_RX_BYTES_PER_PERIOD;

double now_s()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class Board {
public:
    explicit Board(const std::string &elf) : dir_("slosh_hil_board_")
    {
        const int port = free_loopback_port();
        qemu_ = std::make_unique<ChildProcess>(
            std::vector<std::string>{"qemu-system-arm", "-M", "mps2-an386", "-icount", "shift=4,align=on,sleep=on", "-display", "none",
                                     "-monitor", "none", "-serial",
                                     "tcp:127.0.0.1:" + std::to_string(port) + ",server=on,wait=on,nodelay=on", "-kernel", elf},
            dir_.file("qemu.log"));
        link_ = open_tcp_link(port, 20.0);
        slosh_link_parser_init(&parser_);
    }

    void send(std::vector<slosh_link_frame> frames)
    {
        std::vector<uint8_t> out;
        for (slosh_link_frame &f : frames) {
            f.seq = seq_++;
            uint8_t b[SLOSH_LINK_MAX_FRAME];
            const size_t n = slosh_link_encode(&f, b, sizeof b);
            EXPECT_GT(n, 0u);
            out.insert(out.end(), b, b + n);
        }
        link_->write_all(out.data(), out.size(), 5.0);  // one write: QEMU's UART gets it as one burst
    }

    // The next frame of `type` within `timeout` s (others are passed over).
    bool await(uint8_t type, slosh_link_frame &f, double timeout)
    {
        const double end = now_s() + timeout;
        while (now_s() < end) {
            while (slosh_link_parser_next(&parser_, &f))
                if (f.type == type) return true;
            uint8_t buf[512];
            const size_t n = link_->read_some(buf, sizeof buf);
            for (size_t i = 0; i < n; ++i) slosh_link_parser_push(&parser_, buf[i]);
            if (n == 0) ::usleep(1000);
        }
        return false;
    }

    // A STATUS_REQUEST answered: the STATUS and the TIMING frame right after it;
    // `before` goes out in the same write, ahead of the request.
    void status(slosh_hil_status &st, slosh_hil_timing &tm, std::vector<slosh_link_frame> before = {})
    {
        slosh_link_frame f;
        const uint32_t token = ++token_;
        slosh_hil_put_request(token, &f);
        before.push_back(f);
        send(before);
        for (;;) {
            ASSERT_TRUE(await(SLOSH_LINK_STATUS, f, 10.0)) << "no STATUS";
            ASSERT_EQ(slosh_hil_get_status(&f, &st), SLOSH_OK);
            if (st.token == token) break;
        }
        ASSERT_TRUE(await(SLOSH_LINK_TIMING, f, 2.0)) << "no TIMING after the STATUS";
        ASSERT_EQ(slosh_hil_get_timing(&f, &tm), SLOSH_OK);
        EXPECT_EQ(tm.token, token);
    }

private:
    TempDir dir_;
    std::unique_ptr<ChildProcess> qemu_;  // ended by its pid when the board goes out of scope
    std::unique_ptr<TargetLink> link_;
    slosh_link_parser parser_;
    uint16_t seq_ = 0;
    uint32_t token_ = 0;
};

slosh_link_frame tick_frame()
{
    slosh_link_frame f;
    std::memset(&f, 0, sizeof f);
    f.type = SLOSH_LINK_TICK;
    return f;
}

std::string image()
{
    const char *e = std::getenv("SLOSH_HIL_ELF");
    return e ? e : "";
}

}  // namespace

TEST(HilBoard, TakesABurstWithinItsBudgetAndRefusesALoadOnceArmed)
{
    const std::string elf = image();
    if (elf.empty()) GTEST_SKIP() << "SLOSH_HIL_ELF names no HIL image (the arm-m4f preset runs this test with one)";
    ASSERT_TRUE(std::filesystem::exists(elf)) << elf;
    Board board(elf);
    slosh_hil_status st0, st1;
    slosh_hil_timing tm0, tm1;
    board.status(st0, tm0);
    ASSERT_EQ(st0.protocol, SLOSH_HIL_PROTOCOL);
    EXPECT_EQ(tm0.own_overruns, st0.deadline_overruns - st0.late_start_overruns);

    // 300 TICK frames (2 400 bytes) in one write: a host that was descheduled
    // and sent its backlog at once. The board takes at most its budget per
    // period and the link holds the rest: nothing is lost, every frame is
    // parsed, and no tick misses its deadline. (QEMU's UART on a TCP port was
    // measured to hand over about 46 bytes per millisecond by itself, so the
    // budget is a bound here, not a brake; the figures are printed.)
    std::vector<slosh_link_frame> burst(300, tick_frame());
    board.send(burst);
    board.status(st1, tm1);
    std::printf("burst of 2400 bytes: at most %u bytes taken in a period (budget %u), %u periods paced, board ticks %u -> %u\n",
                tm1.rx_bytes_worst, kRxBudget, tm1.rx_paced_periods - tm0.rx_paced_periods, st0.tick, st1.tick);
    EXPECT_EQ(st1.frames - st0.frames, 300u + 1u) << "every TICK and the request parsed";
    EXPECT_EQ(st1.rx_overrun, 0u) << "no byte lost";
    EXPECT_EQ(slosh_hil_frames_bad(&st1), 0u);
    EXPECT_EQ(st1.gaps, 0u);
    EXPECT_LE(tm1.rx_bytes_worst, kRxBudget);
    EXPECT_GE(st1.tick - st0.tick, 2400u / kRxBudget) << "the burst cannot have been taken faster than the budget allows";
    EXPECT_EQ(tm1.own_overruns, st1.deadline_overruns - st1.late_start_overruns);
    EXPECT_EQ(st1.deadline_overruns - st1.late_start_overruns, st0.deadline_overruns - st0.late_start_overruns)
        << "the burst cost the board no deadline";

    // The TICKs armed the session: a law image is refused as out of its state
    // (SLOSH_E_STATE; a broken image is SLOSH_E_RANGE), the built-in law stays.
    slosh_link_frame load, end, loaded;
    const std::vector<uint8_t> part(64, 0x5A);
    ASSERT_EQ(slosh_hil_put_law_load(0, part.data(), static_cast<uint32_t>(part.size()), &load), SLOSH_OK);
    slosh_hil_put_law_load_end(static_cast<uint32_t>(part.size()), &end);
    board.send({load, end});
    ASSERT_TRUE(board.await(SLOSH_LINK_LAW_LOADED, loaded, 10.0)) << "no LAW_LOADED";
    slosh_status result = SLOSH_OK;
    uint32_t n_seg = 1;
    ASSERT_EQ(slosh_hil_get_law_loaded(&loaded, &result, &n_seg), SLOSH_OK);
    EXPECT_EQ(result, SLOSH_E_STATE);
    EXPECT_EQ(n_seg, 0u);
}

// The first LAW_START of a boot re-initialises the controller in the law's
// configuration: a configuration step at rest. Sent at boot with a TICK and a
// STATUS_REQUEST in one write, as the HIL bridge's law scenario does after its
// probe, all three are taken by the board's first tick, which re-initialises,
// arms the session and answers the request: more work than a counted period
// holds in the fixed build (about 29 000 of 25 000 core cycles; the float build's
// about 17 500 fit). The fixed build's tick must overrun, and that overrun must be
// counted as a configuration step's (config_overruns) or, if the tick began late,
// as a late start; never as the run's own, which the HIL verdict holds to 0. The
// longest tick is printed (a tick that overran reads as a whole period).
TEST(HilBoard, ALawStartsReinitialisationIsAConfigurationStep)
{
    const std::string elf = image();
    if (elf.empty()) GTEST_SKIP() << "SLOSH_HIL_ELF names no HIL image (the arm-m4f preset runs this test with one)";
    ASSERT_TRUE(std::filesystem::exists(elf)) << elf;
    const bool fixed = std::filesystem::path(elf).filename().string().find("q31") != std::string::npos;
    Board board(elf);
    slosh_hil_status st0, st;
    slosh_hil_timing tm0, tm;
    slosh_link_frame start;
    slosh_hil_put_law_start(0, &start);
    board.status(st0, tm0, {tick_frame(), start});  // answered by that tick, before its end
    board.status(st, tm);
    std::printf("%s build, re-initialising at board tick %u: overruns %u (late starts %u), own %u, of configuration "
                "%u; longest tick %u core cycles (period %u)\n",
                fixed ? "fixed" : "float", st0.tick - 1u, st.deadline_overruns, st.late_start_overruns,
                tm.own_overruns, tm.config_overruns, st.worst_tick_cycles, st.core_hz / 1000u);
    EXPECT_EQ(st.boots, 1u);
    EXPECT_EQ(st.rejected_setpoints, 0u) << "the LAW_START was followed";
    EXPECT_EQ(tm.own_overruns, tm.config_overruns)
        << "the re-initialising tick is a configuration step, not the run's own overrun";
    if (fixed) {
        EXPECT_GE(tm.config_overruns + st.late_start_overruns, 1u) << "the fixed build's re-initialising tick overran";
    }
}
