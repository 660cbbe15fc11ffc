#pragma once
// The random streams of a study, each a seed derived from the study's master seed (or from an
// execution's seed) by DeriveSeed. Planned execution k draws from stream k; the other
// streams of a master seed sit above every execution index a study may plan, so no two streams
// coincide. (The values are those repmon has always used, so results stay as they were.)

#include <cstdint>

namespace repmon::experiments {

/// The most executions one study may plan (stream ids below this are execution indices).
inline constexpr long kMaxPlannedExecutions = 700'000;

/// Of a master seed: the pilot execution of task t (t < kMaxPilotTasks) that sets the grid.
inline constexpr std::uint64_t kPilotStream = 999'999;
inline constexpr std::uint64_t kMaxPilotTasks = 1'000;
/// Of a master seed: the task draws of the mixed-tasks study's random mixes.
inline constexpr std::uint64_t kMixStream = 777'777;
/// Of a master seed: the alarms study's per-sequence draws (start time, onsets, worn joints).
inline constexpr std::uint64_t kSequenceStream = 888'888;

/// Of a master seed: the in-control study's threshold designs (one stream per window).
inline constexpr std::uint64_t kDesignStream = 755'555;

/// Of an execution's seed: its conditions (temperature, wear) when they are drawn. The
/// simulator itself uses streams 1 to 3 of the same seed (sim/src/disturbances.cpp).
inline constexpr std::uint64_t kConditionsStream = 100;

static_assert(kMixStream >= static_cast<std::uint64_t>(kMaxPlannedExecutions));
static_assert(kPilotStream >= static_cast<std::uint64_t>(kMaxPlannedExecutions));
static_assert(kMixStream < kPilotStream || kMixStream >= kPilotStream + kMaxPilotTasks);
static_assert(kSequenceStream >= static_cast<std::uint64_t>(kMaxPlannedExecutions));
static_assert(kSequenceStream != kMixStream);
static_assert(kSequenceStream < kPilotStream || kSequenceStream >= kPilotStream + kMaxPilotTasks);
static_assert(kDesignStream >= static_cast<std::uint64_t>(kMaxPlannedExecutions));
static_assert(kDesignStream != kMixStream && kDesignStream != kSequenceStream);
static_assert(kDesignStream < kPilotStream || kDesignStream >= kPilotStream + kMaxPilotTasks);

}  // namespace repmon::experiments
