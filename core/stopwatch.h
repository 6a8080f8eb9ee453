// Wall-clock times for the .json files, in seconds.
#pragma once

#include <chrono>

namespace iblab {

using stopwatch_clock = std::chrono::steady_clock;

inline double seconds_since(stopwatch_clock::time_point start) {
    return std::chrono::duration<double>(stopwatch_clock::now() - start).count();
}

}  // namespace iblab
