#include "repmon/monitor/score.hpp"

#include <limits>

#include "repmon/error.hpp"

namespace repmon::monitor {

double StreamScore::FalseAlarmsPerThousand() const {
  return healthy == 0 ? std::numeric_limits<double>::quiet_NaN()
                      : 1000.0 * static_cast<double>(false_alarms) / static_cast<double>(healthy);
}

StreamScore ScoreStream(const std::vector<bool>& alarm, const std::vector<bool>& faulty,
                        long within) {
  if (alarm.size() != faulty.size()) {
    throw InputError("score: needs one label per execution");
  }
  if (within < 0) throw InputError("score: the detection window must be >= 0 executions");
  StreamScore s;
  s.executions = static_cast<long>(alarm.size());
  for (std::size_t k = 0; k < alarm.size(); ++k) {
    const auto index = static_cast<long>(k);
    if (faulty[k]) {
      ++s.faulty;
      if (!s.first_fault) s.first_fault = index;
    } else {
      ++s.healthy;
      s.false_alarms += alarm[k] ? 1 : 0;
    }
    if (alarm[k] && !s.first_alarm) s.first_alarm = index;
    if (alarm[k] && s.first_fault && !s.delay) s.delay = index - *s.first_fault;
  }
  s.detected_within = s.delay && *s.delay <= within;
  s.alarmed_by_first_fault = s.first_fault && s.first_alarm && *s.first_alarm <= *s.first_fault;
  return s;
}

}  // namespace repmon::monitor
