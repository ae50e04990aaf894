// limits.hpp - resource limits of the host tools. Every input that decides how
// much is allocated or computed (a motion's time span and the rate, a path
// duration, the rest after a motion, a smoothing window, a file) is checked
// against these in double precision before anything is allocated or cast to
// an integer; beyond them the tool stops with exit code 2 and a message that
// names the limit.
#pragma once

#include <cstddef>
#include <cstdint>

namespace slosh {

// Most samples one estimator run takes: (t_end - t_start) x rate + 1, and the
// most samples a paper path is sampled at. At 1 kHz: 10^4 s (2.8 hours); the
// trace then holds (2 + N) doubles per sample (at most 560 MB for N = 5).
constexpr double kMaxSamples = 1e7;

// Largest input file read (motion CSV, measured.csv, meta.json): 64 MiB, about
// 5 minutes of a 1 kHz motion log in the full form at full precision.
constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{64} << 20;

// Most samples inside one window of the position-only form's cubic fit
// (+/- --smooth-window); the fit costs this many operations per sample.
constexpr std::size_t kMaxSmoothSamples = 10000;

// `slosh online`: the move must come to rest within this many seconds of
// simulated time (else the run fails with exit code 1), and --rest is at most this.
constexpr double kOnlineMaxMoveSeconds = 120.0;
constexpr double kOnlineMaxRestSeconds = 120.0;

}  // namespace slosh
