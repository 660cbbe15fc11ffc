#pragma once
// The in-control study's unit of work: one monitor on one joint commissioned on one window of a
// sequence, its drift and threshold by each design and ARL target, and what each chart did on
// the sequences the window does not belong to. Private to experiments/src/studies.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "alarms_monitors.hpp"
#include "repmon/monitor/commissioning_diagnostics.hpp"

namespace repmon::experiments::studies::in_control {

using alarms::ExecutionFeatures;
using alarms::kJoints;
using alarms::MonitorSpec;

/// The gamma design of the paper's reading (increments taken as i.i.d.); the resampled
/// executions, each successor drawn within the neighbourhood ChooseNeighbours picks (the
/// pipeline's default); the same with every other execution a successor (exchangeable); and
/// that with the Gandy-Kvaløy guarantee.
enum class Design { kGamma, kResampled, kExchangeable, kGuaranteed };
std::string NameOf(Design design);

/// Executions first .. first + length - 1 of the kept executions of `sequence` (kept index 0 is
/// the sequence's execution `settle`).
struct Window {
  long sequence = 0;
  long first = 0;
  long length = 0;
};

/// Every kept execution: per sequence, its executions from `settle` on.
using Features = std::vector<std::vector<ExecutionFeatures>>;

/// The statistic of a monitor that no commissioning changes, per sequence and joint, from the
/// second kept execution on; empty for the others (computed per window).
using HeldOutStreams = std::vector<std::array<Eigen::VectorXd, kJoints>>;

/// One designed chart, and its alarms on the held-out sequences (restarted after each).
struct Chart {
  Design design = Design::kGamma;
  std::size_t target = 0;  ///< index into the config's `arl`
  std::string refusal;     ///< why the design gave no threshold; empty when it gave one
  double drift = std::numeric_limits<double>::quiet_NaN();
  double threshold = std::numeric_limits<double>::quiet_NaN();
  long neighbours = -1;  ///< of a resampled consecutive design (0: all); -1 for the others
  long steps = 0, alarms = 0;
  /// The diagnostics of the commissioning statistic withhold the target's promise
  /// (alarms::PromiseWithheld: a trend, or for a reference statistic one not ruled out).
  bool promise_withheld = false;

  bool Designed() const { return refusal.empty(); }
  /// The conditional in-control ARL measured: steps per alarm (infinite without alarms).
  double MeasuredRunLength() const {
    return alarms > 0 ? static_cast<double>(steps) / static_cast<double>(alarms)
                      : std::numeric_limits<double>::infinity();
  }
};

/// One monitor on one joint of one window.
struct WindowOutcome {
  std::size_t monitor = 0, joint = 0;
  Window window;
  /// Of the commissioning statistic that sets the drift (its increments, or the reference
  /// distances of the second half).
  monitor::CommissioningDiagnostics diagnostics;
  /// Consecutive monitors: of the distance of each commissioning execution to the first.
  std::optional<monitor::CommissioningDiagnostics> exchangeability;
  std::vector<Chart> charts;

  /// A trend in the statistic, or in the distances to the first execution (which the walked
  /// design answers with its neighbourhood; only the statistic's own withholds a promise).
  bool Flagged() const {
    return diagnostics.Trends() || (exchangeability && exchangeability->Trends());
  }
};

/// Designs and runs every chart of `spec` on joint `joint` commissioned on `window`; `held_out`
/// is the monitor's cached statistic (or empty); `seed` seeds its simulated designs, which poll
/// `stop` (Interrupted once it is set; null: never).
WindowOutcome StudyWindow(const InControlConfig& c, const MonitorSpec& spec, std::size_t joint,
                          const Window& window, const Features& features,
                          const HeldOutStreams& held_out, std::uint64_t seed,
                          const std::atomic<bool>* stop);

}  // namespace repmon::experiments::studies::in_control
