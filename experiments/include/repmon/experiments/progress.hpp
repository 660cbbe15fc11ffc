#pragma once
// Progress of a long phase on stderr: what it does, how far, the time so far and an estimate
// of the rest. At most one line per period, the first after half a period, and the last
// when the phase ends (always, or only if an earlier line was printed); on a terminal each line
// replaces the one before, otherwise each is a line of its own (a log file keeps them all).

#include <chrono>
#include <functional>
#include <string>

namespace repmon::experiments {

class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;
  /// The period of the phases a user waits on; at most this long without a sign of life.
  static constexpr std::chrono::seconds kDefaultPeriod{10};

  /// Whether the phase's end is reported when no line came before it.
  enum class Final { kAlways, kIfBegun };

  /// `what` reads after "N/M": "commissionings designed and run", "cases checked". Prints
  /// nothing at all when `quiet`.
  ProgressLine(std::string prefix, std::string what, long total, bool quiet,
               Final final = Final::kAlways, Clock::duration period = kDefaultPeriod);
  ~ProgressLine();  // ends a terminal's line, if one was begun
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `done` of the total are finished; prints when a period has passed since the last line,
  /// or when `done` reaches the total (as `final` says). One thread calls it.
  void Update(long done);

 private:
  std::string prefix_, what_;
  long total_;
  bool quiet_, terminal_;
  Final final_;
  Clock::duration period_;
  Clock::time_point start_, last_;
  bool printed_ = false, ended_ = false;

  void Print(long done, Clock::time_point now);
};

/// A progress callback (done, total, what is counted) for a phase whose size is known only once
/// it runs, such as a threshold design (monitor::DesignControl): each kind of count gets its own
/// ProgressLine(prefix, what, total, quiet, kIfBegun), begun at its first report.
std::function<void(long long, long long, const char*)> LazyProgress(std::string prefix, bool quiet);

}  // namespace repmon::experiments
