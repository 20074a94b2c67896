#pragma once
// Wall-clock timing of the run's stages (runner, video worker, bench).
#include <chrono>

namespace reemvs {

using Clock = std::chrono::steady_clock;

// Seconds from t0 to now.
inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace reemvs
