#include "repmon/experiments/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace repmon::experiments {

ProgressLine::ProgressLine(std::string prefix, std::string what, long total, bool quiet,
                           Final final, Clock::duration period)
    : prefix_(std::move(prefix)),
      what_(std::move(what)),
      total_(total),
      quiet_(quiet),
      terminal_(::isatty(2) != 0),
      final_(final),
      period_(period),
      start_(Clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() {
  if (printed_ && terminal_) std::cerr << "\n" << std::flush;
}

void ProgressLine::Update(long done) {
  if (quiet_ || ended_) return;
  const Clock::time_point now = Clock::now();
  const bool end = done >= total_ && (printed_ || final_ == Final::kAlways);
  // The first line comes after half a period, so that a phase is never silent for a whole one.
  const Clock::duration wait = printed_ ? period_ : period_ / 2;
  if (now - last_ >= wait || end) Print(done, now);
}

void ProgressLine::Print(long done, Clock::time_point now) {
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::ostringstream line;
  line << prefix_ << ": " << done << "/" << total_ << " " << what_ << ", "
       << static_cast<long>(elapsed) << " s";
  if (done > 0 && done < total_) {
    const double rest = elapsed * static_cast<double>(total_ - done) / static_cast<double>(done);
    line << ", about " << static_cast<long>(std::ceil(rest)) << " s left";
  }
  std::cerr << (terminal_ ? "\r" : "") << line.str() << (terminal_ ? "\x1b[K" : "\n") << std::flush;
  last_ = now;
  printed_ = true;
  ended_ = done >= total_;
}

std::function<void(long long, long long, const char*)> LazyProgress(std::string prefix,
                                                                    bool quiet) {
  struct Phase {
    std::string what;
    long long done = 0;
    std::optional<ProgressLine> line;
  };
  auto phase = std::make_shared<Phase>();
  return [phase, prefix = std::move(prefix), quiet](long long done, long long total,
                                                    const char* what) {
    // Another kind of count, or a count begun again, is another phase.
    if (!phase->line || phase->what != what || done < phase->done) {
      phase->line.reset();
      phase->what = what;
      phase->line.emplace(prefix, what, static_cast<long>(total), quiet,
                          ProgressLine::Final::kIfBegun);
    }
    phase->done = done;
    phase->line->Update(static_cast<long>(done));
  };
}

}  // namespace repmon::experiments
