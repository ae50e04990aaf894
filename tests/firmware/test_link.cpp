// Framed link: CRC reference value, round trips, and every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <cstring>
#include <random>
#include <vector>

#include "slosh/slosh_link_codec.h"

namespace {

std::vector<uint8_t> frame_bytes(uint8_t type, uint16_t seq, const std::vector<uint8_t> &payload)
{
    slosh_link_frame f;
    f.type = type;
    f.seq = seq;
    f.len = static_cast<uint8_t>(payload.size());
    if (!payload.empty()) std::memcpy(f.payload, payload.data(), payload.size());
    std::vector<uint8_t> out(SLOSH_LINK_MAX_FRAME);
    out.resize(slosh_link_encode(&f, out.data(), out.size()));
    return out;
}

std::vector<slosh_link_frame> feed(slosh_link_parser &p, const std::vector<uint8_t> &bytes)
{
    std::vector<slosh_link_frame> got;
    for (uint8_t b : bytes) {
        slosh_link_parser_push(&p, b);
        slosh_link_frame f;
        while (slosh_link_parser_next(&p, &f)) got.push_back(f);
    }
    return got;
}

}  // namespace

TEST(Link, Crc16CcittFalseCheckValue)
{
    const char *check = "123456789";  // the catalogue check value of CRC-16/CCITT-FALSE is 0x29B1
    EXPECT_EQ(slosh_crc16(reinterpret_cast<const uint8_t *>(check), 9, 0xFFFF), 0x29B1);
}

TEST(Link, RoundTripAllSizes)
{
    slosh_link_parser p;
    slosh_link_parser_init(&p);
    std::mt19937 rng(1);
    uint16_t seq = 65530;  // wraps through 0
    for (int len = 0; len <= static_cast<int>(SLOSH_LINK_MAX_PAYLOAD); ++len) {
        std::vector<uint8_t> payload(static_cast<size_t>(len));
        for (auto &b : payload) b = static_cast<uint8_t>(rng());
        const auto bytes = frame_bytes(SLOSH_LINK_TICK, seq, payload);
        ASSERT_EQ(bytes.size(), payload.size() + SLOSH_LINK_OVERHEAD);
        const auto got = feed(p, bytes);
        ASSERT_EQ(got.size(), 1u) << "len " << len;
        EXPECT_EQ(got[0].seq, seq);
        EXPECT_EQ(got[0].len, len);
        if (!payload.empty()) {
            EXPECT_EQ(std::memcmp(got[0].payload, payload.data(), payload.size()), 0);
        }
        ++seq;
    }
    EXPECT_EQ(p.stats.frames, SLOSH_LINK_MAX_PAYLOAD + 1);
    EXPECT_EQ(p.stats.bad_crc + p.stats.skipped + p.stats.truncated + p.stats.gaps, 0u);
    slosh_link_frame big;
    big.type = SLOSH_LINK_TICK;
    big.len = SLOSH_LINK_MAX_PAYLOAD + 1;
    uint8_t out[256];
    EXPECT_EQ(slosh_link_encode(&big, out, sizeof out), 0u);
    big.len = 4;
    big.type = SLOSH_LINK_TIMING + 1;  // beyond the last type
    EXPECT_EQ(slosh_link_encode(&big, out, sizeof out), 0u);
    big.type = SLOSH_LINK_TICK;
    EXPECT_EQ(slosh_link_encode(&big, out, 11), 0u);  // capacity too small
}

// Every single-byte corruption of a frame (each of its 18 positions replaced
// by each of the 255 other values) is rejected, and the good frame right
// behind it still arrives. A corrupted LEN that claims more bytes than the
// two frames hold keeps the parser waiting, so the good frame arrives only
// once enough later bytes follow: here zero padding, as in the PIL slots
// (at most SLOSH_LINK_MAX_FRAME bytes are needed). Those cases are counted.
TEST(Link, CorruptedBytesAreRejectedAndTheNextFrameSurvives)
{
    const std::vector<uint8_t> payload = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    const auto good = frame_bytes(SLOSH_LINK_TICK, 7, payload);
    int tried = 0, needed_padding = 0;
    for (size_t i = 0; i < good.size(); ++i)
        for (int f = 1; f < 256; ++f) {
            const uint8_t flip = static_cast<uint8_t>(f);
            ++tried;
            slosh_link_parser p;
            slosh_link_parser_init(&p);
            auto bad = frame_bytes(SLOSH_LINK_TICK, 6, payload);
            bad[i] ^= flip;
            auto stream = bad;
            stream.insert(stream.end(), good.begin(), good.end());
            auto got = feed(p, stream);
            if (got.empty()) {
                ++needed_padding;
                got = feed(p, std::vector<uint8_t>(SLOSH_LINK_MAX_FRAME, 0));
            }
            ASSERT_EQ(got.size(), 1u) << "byte " << i << " flip " << int(flip);
            EXPECT_EQ(got[0].seq, 7);
            EXPECT_EQ(std::memcmp(got[0].payload, payload.data(), payload.size()), 0);
            const slosh_link_stats &s = p.stats;
            ASSERT_GT(s.bad_crc + s.oversized + s.bad_type + s.truncated + s.skipped, 0u)
                << "byte " << i << " flip " << int(flip);
        }
    std::printf("%d single-byte corruptions rejected; in %d of them (a longer LEN) the good frame behind waited "
                "for later bytes\n", tried, needed_padding);
    EXPECT_EQ(tried, 18 * 255);
    EXPECT_EQ(needed_padding, 72);  // LEN 29..100: a frame longer than the 36 bytes present
}

TEST(Link, TruncatedOversizedRepeatedAndOutOfOrder)
{
    const std::vector<uint8_t> payload(20, 0x42);
    slosh_link_parser p;
    slosh_link_parser_init(&p);
    // A frame cut short, then a complete one.
    auto a = frame_bytes(SLOSH_LINK_TICK, 1, payload), b = frame_bytes(SLOSH_LINK_TICK, 2, payload);
    std::vector<uint8_t> s(a.begin(), a.begin() + 12);
    std::copy(b.begin(), b.end(), std::back_inserter(s));
    auto got = feed(p, s);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].seq, 2);
    EXPECT_EQ(p.stats.truncated, 1u);
    // Cut short, then silence.
    feed(p, std::vector<uint8_t>(a.begin(), a.begin() + 9));
    slosh_link_parser_idle(&p);
    EXPECT_EQ(p.stats.truncated, 2u);
    // Oversized length.
    feed(p, {SLOSH_LINK_SYNC0, SLOSH_LINK_SYNC1, 0xFF, SLOSH_LINK_TICK, 0, 0});
    EXPECT_EQ(p.stats.oversized, 1u);
    // Repeated, out of order, gap.
    got = feed(p, frame_bytes(SLOSH_LINK_TICK, 2, payload));
    EXPECT_TRUE(got.empty());
    EXPECT_EQ(p.stats.repeated, 1u);
    got = feed(p, frame_bytes(SLOSH_LINK_TICK, 1, payload));
    EXPECT_TRUE(got.empty());
    EXPECT_EQ(p.stats.out_of_order, 1u);
    got = feed(p, frame_bytes(SLOSH_LINK_TICK, 5, payload));
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(p.stats.gaps, 1u);
    // Bad type.
    feed(p, {SLOSH_LINK_SYNC0, SLOSH_LINK_SYNC1, 0x00, 0x77});
    EXPECT_EQ(p.stats.bad_type, 1u);
}

TEST(Link, FramesAmongRandomBytesAreFound)
{
    std::mt19937 rng(5);
    slosh_link_parser p;
    slosh_link_parser_init(&p);
    std::vector<uint8_t> stream;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
        const int junk = static_cast<int>(rng() % 12);
        for (int j = 0; j < junk; ++j) stream.push_back(static_cast<uint8_t>(rng() & 0x7F));  // never a sync
        std::vector<uint8_t> payload(rng() % 40);
        for (auto &b : payload) b = static_cast<uint8_t>(rng());
        const auto f = frame_bytes(SLOSH_LINK_OUTPUT, static_cast<uint16_t>(k), payload);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    const auto got = feed(p, stream);
    ASSERT_EQ(got.size(), static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) EXPECT_EQ(got[static_cast<size_t>(k)].seq, k);
}

TEST(Link, SetpointAndOutputCodecs)
{
    slosh_setpoint sp{{0.1, -0.2, 0.3}, 1.5, {1.0, 3.0, 30.0, 0.0}, {4.0, 20.0, 400.0, 0.0}, 1};
    slosh_link_frame f;
    slosh_link_put_setpoint(&sp, &f);
    slosh_setpoint back;
    ASSERT_EQ(slosh_link_get_setpoint(&f, &back), SLOSH_OK);
    EXPECT_FLOAT_EQ(back.target[1], -0.2f);
    EXPECT_FLOAT_EQ(back.rot.jerk, 400.0f);
    EXPECT_EQ(back.tilt, 1);
    f.len--;
    EXPECT_EQ(slosh_link_get_setpoint(&f, &back), SLOSH_E_RANGE);
    slosh_ctrl_output o{};
    o.position[2] = 0.25;
    o.quat[0] = 1;
    o.eta_pen = 0.004;
    o.flags = SLOSH_CTRL_MOVING | SLOSH_CTRL_REJECTED;
    slosh_link_put_output(&o, 1234, &f);
    slosh_ctrl_output ob{};
    uint32_t tick = 0;
    ASSERT_EQ(slosh_link_get_output(&f, &ob, &tick), SLOSH_OK);
    EXPECT_EQ(tick, 1234u);
    EXPECT_FLOAT_EQ(ob.position[2], 0.25f);
    EXPECT_FLOAT_EQ(ob.eta_pen, 0.004f);
    EXPECT_EQ(ob.flags, o.flags);
}
