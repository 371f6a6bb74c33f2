#pragma once
// The tool's motion between two updates of a force benchmark: a sway of ±50 µm at 5 µm a tick (a
// tool at 5 mm/s in a 1 kHz loop), so that what an update keeps for the next (the carried bounds
// of haptics/carried_bounds.h) saves what it saves in a run and no more: a benchmark that held
// the tool still would be read from its memory alone.

namespace hapnav::bench {

/// Offset (m) of update k from the benchmark's pose: a triangle wave of 5 µm steps, period 40.
inline double ToolSway(long k) {
  constexpr double kStep_m = 5e-6;
  const long phase = k % 40;
  return kStep_m * static_cast<double>(phase < 20 ? phase - 10 : 30 - phase);
}

}  // namespace hapnav::bench
