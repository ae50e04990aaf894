// Session link (slosh_session_link.h), the type-free part of both link
// sessions: what a frame does, bad-frame and refusal counters, and the
// command timeout that fires once per silence and re-arms on a valid frame.
// Linked against the type-free firmware library only.
#include <gtest/gtest.h>

#include "slosh/slosh_session_link.h"

namespace {

slosh_link_frame frame(uint8_t type, uint8_t len)
{
    slosh_link_frame f{};
    f.type = type;
    f.len = len;
    return f;
}

}  // namespace

TEST(SessionLink, InitSetsTheDefaultTimeoutAndClearsTheCounters)
{
    slosh_session_link l;
    l.bad_frames = 7;
    slosh_session_link_init(&l, 0);
    EXPECT_EQ(l.timeout_ticks, SLOSH_SESSION_DEFAULT_TIMEOUT);
    EXPECT_EQ(l.silent_ticks, 0u);
    EXPECT_EQ(l.stopped, 0);
    EXPECT_EQ(l.bad_frames, 0u);
    EXPECT_EQ(l.rejected_setpoints, 0u);
    EXPECT_EQ(l.timeouts, 0u);
    slosh_session_link_init(&l, 5);
    EXPECT_EQ(l.timeout_ticks, 5u);
}

TEST(SessionLink, FramesGiveTheirActionAndBadOnesAreCounted)
{
    slosh_session_link l;
    slosh_session_link_init(&l, 100);
    const slosh_link_frame sp = frame(SLOSH_LINK_SETPOINT, SLOSH_LINK_SETPOINT_SIZE);
    const slosh_link_frame tick = frame(SLOSH_LINK_TICK, 0);
    EXPECT_EQ(slosh_session_link_take(&l, &sp, 1), SLOSH_SESSION_SETPOINT);
    EXPECT_EQ(slosh_session_link_take(&l, &tick, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(l.bad_frames, 0u);
    // A SETPOINT frame the codec did not decode, a TICK with a payload, an OUTPUT frame: bad, no new setpoint.
    const slosh_link_frame bad[] = {sp, frame(SLOSH_LINK_TICK, 4), frame(SLOSH_LINK_OUTPUT, SLOSH_LINK_OUTPUT_SIZE)};
    for (const slosh_link_frame &f : bad) EXPECT_EQ(slosh_session_link_take(&l, &f, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(l.bad_frames, 3u);
    EXPECT_EQ(l.silent_ticks, 4u);  // nothing and the bad frames are silence
    EXPECT_EQ(slosh_session_link_result(&l, SLOSH_OK), SLOSH_OK);
    EXPECT_EQ(slosh_session_link_result(&l, SLOSH_E_RANGE), SLOSH_E_RANGE);
    EXPECT_EQ(l.rejected_setpoints, 1u);
}

TEST(SessionLink, TimeoutFiresOncePerSilenceAndAValidFrameRearmsIt)
{
    slosh_session_link l;
    slosh_session_link_init(&l, 3);
    const slosh_link_frame tick = frame(SLOSH_LINK_TICK, 0);
    const slosh_link_frame junk = frame(SLOSH_LINK_OUTPUT, 0);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(slosh_session_link_take(&l, &junk, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_STOP);  // the third silent tick
    EXPECT_EQ(l.stopped, 1);
    for (int k = 0; k < 10; ++k) EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(l.timeouts, 1u);
    EXPECT_EQ(slosh_session_link_take(&l, &tick, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(l.stopped, 0);
    EXPECT_EQ(l.silent_ticks, 0u);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_HOLD);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_STOP);
    EXPECT_EQ(l.timeouts, 2u);
    EXPECT_EQ(l.bad_frames, 1u);
}

TEST(SessionLink, TimeoutOfOneTickStopsOnTheFirstSilentTick)
{
    slosh_session_link l;
    slosh_session_link_init(&l, 1);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_STOP);
    EXPECT_EQ(slosh_session_link_take(&l, nullptr, 0), SLOSH_SESSION_HOLD);
}
