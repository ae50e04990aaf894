// test_hil_parts.cpp - the HIL image's board-independent parts on the host:
// the UART byte ring (against a std::deque model under random interleaving,
// and at the wrap of its uint32 indices), the watchdog reload value (against
// exact integer arithmetic), the software watchdog (its expiry period
// counted), the boot record across simulated resets, and the STATUS and
// STATUS_REQUEST codecs (round trip, refusals, through the frame encoder and
// parser).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <random>
#include <vector>

#include "slosh/slosh_byte_ring.h"
#include "slosh/slosh_hil_status.h"
#include "slosh/slosh_link_bytes.h"
#include "slosh/slosh_watchdog.h"

TEST(ByteRing, RefusesBadSizes)
{
    uint8_t buf[16];
    slosh_byte_ring r;
    EXPECT_EQ(slosh_byte_ring_init(&r, buf, 0), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_byte_ring_init(&r, buf, 1), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_byte_ring_init(&r, buf, 12), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_byte_ring_init(nullptr, buf, 16), SLOSH_E_NULL);
    EXPECT_EQ(slosh_byte_ring_init(&r, nullptr, 16), SLOSH_E_NULL);
    EXPECT_EQ(slosh_byte_ring_init(&r, buf, 16), SLOSH_OK);
}

TEST(ByteRing, MatchesAQueueModel)
{
    std::mt19937 rng(7);
    for (uint32_t start : {0u, 0xFFFFFF00u}) {  // also across the wrap of the free-running indices
        uint8_t buf[64];
        slosh_byte_ring r;
        ASSERT_EQ(slosh_byte_ring_init(&r, buf, sizeof buf), SLOSH_OK);
        r.head = r.tail = start;
        std::deque<uint8_t> model;
        uint32_t dropped = 0;
        for (int step = 0; step < 200000; ++step) {
            const int op = static_cast<int>(rng() % 3);
            if (op == 0) {
                const uint8_t b = static_cast<uint8_t>(rng());
                const int ok = slosh_byte_ring_put(&r, b);
                ASSERT_EQ(ok, model.size() < 64 ? 1 : 0);
                if (ok) model.push_back(b);
                else ++dropped;
            } else if (op == 1) {
                std::vector<uint8_t> f(rng() % 20);
                for (auto &x : f) x = static_cast<uint8_t>(rng());
                const int ok = slosh_byte_ring_put_all(&r, f.data(), f.size());
                ASSERT_EQ(ok, model.size() + f.size() <= 64 ? 1 : 0);  // all or nothing
                if (ok) model.insert(model.end(), f.begin(), f.end());
                else dropped += static_cast<uint32_t>(f.size());
            } else {
                uint8_t b;
                const int got = slosh_byte_ring_take(&r, &b);
                ASSERT_EQ(got, model.empty() ? 0 : 1);
                if (got) {
                    ASSERT_EQ(b, model.front());
                    model.pop_front();
                }
            }
            ASSERT_EQ(slosh_byte_ring_count(&r), model.size());
            ASSERT_EQ(slosh_byte_ring_space(&r), 64 - model.size());
            ASSERT_EQ(r.dropped, dropped);
        }
    }
}

TEST(Watchdog, LoadValue)
{
    uint32_t load = 0;
    ASSERT_EQ(slosh_watchdog_load(25000000u, 500000u, &load), SLOSH_OK);
    EXPECT_EQ(load, 25000000ull * 500000ull / 1000000ull - 1ull);  // 12 499 999 cycles
    ASSERT_EQ(slosh_watchdog_load(25000000u, 1u, &load), SLOSH_OK);
    EXPECT_EQ(load, 24u);
    EXPECT_EQ(slosh_watchdog_load(1000000u, 1u, &load), SLOSH_E_RANGE);  // one cycle
    EXPECT_EQ(slosh_watchdog_load(4000000000u, 4000000000u, &load), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_watchdog_load(25000000u, 1000u, nullptr), SLOSH_E_NULL);
}

TEST(Watchdog, SoftwareWatchdogExpiresOnceAfterItsLimit)
{
    slosh_soft_watchdog w;
    slosh_soft_watchdog_init(&w, 5);
    for (int round = 0; round < 3; ++round) {
        for (int i = 0; i < 4; ++i) EXPECT_EQ(slosh_soft_watchdog_period(&w), 0);
        slosh_soft_watchdog_kick(&w);  // kicked in time: never expires
    }
    int fired = 0, at = -1;
    for (int i = 1; i <= 20; ++i)
        if (slosh_soft_watchdog_period(&w)) {
            ++fired;
            at = i;
        }
    EXPECT_EQ(fired, 1);
    EXPECT_EQ(at, 5);
    slosh_soft_watchdog_kick(&w);
    for (int i = 1; i <= 5; ++i) EXPECT_EQ(slosh_soft_watchdog_period(&w), i == 5 ? 1 : 0);
    slosh_soft_watchdog_init(&w, 0);  // disabled
    for (int i = 0; i < 100; ++i) EXPECT_EQ(slosh_soft_watchdog_period(&w), 0);
}

TEST(Watchdog, BootRecordAcrossResets)
{
    slosh_boot_record r;
    std::memset(&r, 0xA7, sizeof r);  // power-on garbage
    EXPECT_EQ(slosh_boot_record_start(&r), SLOSH_BOOT_POWER_ON);
    EXPECT_EQ(r.boots, 1u);
    slosh_boot_record_arm(&r, SLOSH_BOOT_WATCHDOG);
    EXPECT_EQ(slosh_boot_record_start(&r), SLOSH_BOOT_WATCHDOG);
    EXPECT_EQ(r.boots, 2u);
    EXPECT_EQ(slosh_boot_record_start(&r), SLOSH_BOOT_RESET);  // nobody recorded this one
    EXPECT_EQ(r.boots, 3u);
    r.boots ^= 0x10;  // a corrupted record starts over
    EXPECT_EQ(slosh_boot_record_start(&r), SLOSH_BOOT_POWER_ON);
    EXPECT_EQ(r.boots, 1u);
}

// A frame of `payload` bytes encoded and parsed back: the frame the parser gives.
static void through_link(slosh_link_frame f, size_t payload, slosh_link_frame &g)
{
    f.seq = 9;
    uint8_t bytes[SLOSH_LINK_MAX_FRAME];
    const size_t n = slosh_link_encode(&f, bytes, sizeof bytes);
    ASSERT_EQ(n, payload + SLOSH_LINK_OVERHEAD);
    slosh_link_parser p;
    slosh_link_parser_init(&p);
    for (size_t i = 0; i < n; ++i) slosh_link_parser_push(&p, bytes[i]);
    ASSERT_EQ(slosh_link_parser_next(&p, &g), 1);
}

// The TIMING frame keeps the last SLOSH_HIL_TIMING_RECORDS (6) own overruns and carries them oldest
// first, through the link's encoder and parser.
TEST(HilTiming, KeepsTheLastRecordsOldestFirst)
{
    for (uint32_t recorded : {0u, 3u, 6u, 7u, 11u, 35u}) {
        slosh_hil_timing t;
        std::memset(&t, 0, sizeof t);
        t.token = 77;
        t.rx_bytes_worst = 191;
        t.rx_paced_periods = 4;
        t.config_overruns = recorded / 2;
        for (uint32_t i = 0; i < recorded; ++i) slosh_hil_timing_record(&t, 1000u + i, 10u + i, 100u + i);
        EXPECT_EQ(t.own_overruns, recorded);
        slosh_link_frame f, g;
        slosh_hil_put_timing(&t, &f);
        ASSERT_NO_FATAL_FAILURE(through_link(f, SLOSH_HIL_TIMING_SIZE, g));
        slosh_hil_timing back;
        ASSERT_EQ(slosh_hil_get_timing(&g, &back), SLOSH_OK);
        EXPECT_EQ(back.token, 77u);
        EXPECT_EQ(back.rx_bytes_worst, 191u);
        EXPECT_EQ(back.rx_paced_periods, 4u);
        EXPECT_EQ(back.own_overruns, recorded);
        EXPECT_EQ(back.config_overruns, recorded / 2);
        const uint32_t kept = std::min(recorded, SLOSH_HIL_TIMING_RECORDS);
        const uint32_t oldest = recorded - kept;  // the index of the oldest record kept
        for (uint32_t i = 0; i < kept; ++i) {
            EXPECT_EQ(back.own_tick[i], 1000u + oldest + i) << recorded << " records, slot " << i;
            EXPECT_EQ(back.own_rx_bytes[i], 10u + oldest + i);
            EXPECT_EQ(back.own_late[i], 100u + oldest + i);
        }
        g.len--;
        EXPECT_EQ(slosh_hil_get_timing(&g, &back), SLOSH_E_RANGE);
        g.len++;
        g.type = SLOSH_LINK_STATUS;
        EXPECT_EQ(slosh_hil_get_timing(&g, &back), SLOSH_E_RANGE);
        EXPECT_EQ(slosh_hil_get_timing(nullptr, &back), SLOSH_E_NULL);
    }
}

TEST(HilStatus, RoundTripsThroughTheLink)
{
    slosh_hil_status s;
    uint32_t *w = reinterpret_cast<uint32_t *>(&s);
    static_assert(sizeof(slosh_hil_status) == 4 * SLOSH_HIL_STATUS_WORDS, "one u32 per word");
    for (uint32_t i = 0; i < SLOSH_HIL_STATUS_WORDS; ++i) w[i] = 0x01020304u * (i + 1);  // every word distinct
    s.protocol = SLOSH_HIL_PROTOCOL;
    slosh_link_frame f, g;
    slosh_hil_put_status(&s, &f);
    ASSERT_NO_FATAL_FAILURE(through_link(f, SLOSH_HIL_STATUS_SIZE, g));
    slosh_hil_status back;
    ASSERT_EQ(slosh_hil_get_status(&g, &back), SLOSH_OK);
    EXPECT_EQ(std::memcmp(&s, &back, sizeof s), 0);
    EXPECT_EQ(slosh_hil_frames_bad(&back), back.bad_crc + back.oversized + back.bad_type + back.truncated + back.repeated +
                                               back.out_of_order);
    g.len--;
    EXPECT_EQ(slosh_hil_get_status(&g, &back), SLOSH_E_RANGE);
    g.len++;
    g.type = SLOSH_LINK_OUTPUT;
    EXPECT_EQ(slosh_hil_get_status(&g, &back), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_hil_status_protocol(&g), 0u);
    g.type = SLOSH_LINK_STATUS;
    EXPECT_EQ(slosh_hil_status_protocol(&g), SLOSH_HIL_PROTOCOL);

    // Another version is refused and named: the word after the token, or 1
    // for the 24-word frame of the images from before versioning.
    slosh_link_frame other = g;
    slosh_link_put_u32(other.payload + 4, SLOSH_HIL_PROTOCOL + 1);
    EXPECT_EQ(slosh_hil_get_status(&other, &back), SLOSH_E_RANGE);
    EXPECT_EQ(back.protocol, SLOSH_HIL_PROTOCOL + 1);
    EXPECT_EQ(back.tick, 0u);
    other = g;
    other.len = 24 * 4;
    EXPECT_EQ(slosh_hil_get_status(&other, &back), SLOSH_E_RANGE);
    EXPECT_EQ(back.protocol, 1u);

    slosh_hil_put_request(0xDEADBEEFu, &f);
    uint32_t token = 0;
    ASSERT_EQ(slosh_hil_get_request(&f, &token), SLOSH_OK);
    EXPECT_EQ(token, 0xDEADBEEFu);
    f.len = 3;
    EXPECT_EQ(slosh_hil_get_request(&f, &token), SLOSH_E_RANGE);
    // LAW_START: the start tick round-trips through the frame and the wire; another length or type is refused.
    slosh_hil_put_law_start(0x01020304u, &f);
    EXPECT_EQ(f.type, SLOSH_LINK_LAW_START);
    f.seq = 7;
    uint8_t bytes[SLOSH_LINK_MAX_FRAME];
    const size_t nl = slosh_link_encode(&f, bytes, sizeof bytes);
    ASSERT_EQ(nl, SLOSH_LINK_OVERHEAD + SLOSH_LINK_LAW_START_SIZE);
    slosh_link_parser lp;
    slosh_link_parser_init(&lp);
    slosh_link_frame got;
    ASSERT_EQ(slosh_link_parser_take_slot(&lp, bytes, nl, &got), 1);
    uint32_t start = 0;
    ASSERT_EQ(slosh_hil_get_law_start(&got, &start), SLOSH_OK);
    EXPECT_EQ(start, 0x01020304u);
    got.len = 3;
    EXPECT_EQ(slosh_hil_get_law_start(&got, &start), SLOSH_E_RANGE);
    got.len = 4;
    got.type = SLOSH_LINK_STATUS_REQUEST;
    EXPECT_EQ(slosh_hil_get_law_start(&got, &start), SLOSH_E_RANGE);
    EXPECT_EQ(slosh_hil_get_law_start(nullptr, &start), SLOSH_E_NULL);
    // The new types pass the parser; one beyond them is refused.
    for (uint8_t t : {SLOSH_LINK_STATUS_REQUEST, SLOSH_LINK_STATUS, SLOSH_LINK_TEST_STALL, SLOSH_LINK_LAW_START,
                      SLOSH_LINK_LAW_LOAD, SLOSH_LINK_LAW_LOAD_END, SLOSH_LINK_LAW_LOADED, SLOSH_LINK_TIMING}) {
        slosh_link_frame k;
        std::memset(&k, 0, sizeof k);
        k.type = t;
        EXPECT_GT(slosh_link_encode(&k, bytes, sizeof bytes), 0u);
    }
    slosh_link_frame k;
    std::memset(&k, 0, sizeof k);
    k.type = SLOSH_LINK_TIMING + 1;
    EXPECT_EQ(slosh_link_encode(&k, bytes, sizeof bytes), 0u);
}
