// Scoring a stream's alarms against its labels, on cases counted by hand.
#include "repmon/monitor/score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "repmon/error.hpp"

namespace repmon::monitor {
namespace {

TEST(ScoreStream, CountsAHandCheckedStream) {
  // Executions 0..9; faulty from 6 on; alarms on 2 (healthy: a false alarm), 8 and 9.
  const std::vector<bool> alarm = {false, false, true,  false, false,
                                   false, false, false, true,  true};
  const std::vector<bool> faulty = {false, false, false, false, false,
                                    false, true,  true,  true,  true};
  const StreamScore s = ScoreStream(alarm, faulty, 1);
  EXPECT_EQ(s.executions, 10);
  EXPECT_EQ(s.healthy, 6);
  EXPECT_EQ(s.faulty, 4);
  EXPECT_EQ(s.false_alarms, 1);
  EXPECT_DOUBLE_EQ(s.FalseAlarmsPerThousand(), 1000.0 / 6.0);
  EXPECT_EQ(s.first_fault, 6);
  EXPECT_EQ(s.first_alarm, 2);
  EXPECT_EQ(s.delay, 2);            // 8 - 6
  EXPECT_FALSE(s.detected_within);  // 2 > 1
  EXPECT_TRUE(ScoreStream(alarm, faulty, 2).detected_within);
  EXPECT_TRUE(s.alarmed_by_first_fault);  // the alarm at 2 came before the fault at 6
}

TEST(ScoreStream, AHealthyStreamAndAMissedFault) {
  const std::vector<bool> quiet = {false, false, false, false};
  const std::vector<bool> none = {false, false, false, false};
  const StreamScore healthy = ScoreStream(quiet, none, 0);
  EXPECT_EQ(healthy.false_alarms, 0);
  EXPECT_FALSE(healthy.first_fault);
  EXPECT_FALSE(healthy.delay);
  EXPECT_FALSE(healthy.detected_within);
  const std::vector<bool> late = {false, true, true, true};
  const StreamScore missed = ScoreStream(quiet, late, 5);
  EXPECT_EQ(missed.first_fault, 1);
  EXPECT_FALSE(missed.delay);
  EXPECT_FALSE(missed.detected_within);
  EXPECT_FALSE(missed.alarmed_by_first_fault);
  // An alarm on the first faulty execution itself: delay 0, detected with any window.
  const std::vector<bool> on_it = {false, true, false, false};
  EXPECT_EQ(ScoreStream(on_it, late, 0).delay, 0);
  EXPECT_TRUE(ScoreStream(on_it, late, 0).detected_within);
  const std::vector<bool> all_faulty = {true, true};
  EXPECT_TRUE(std::isnan(ScoreStream(all_faulty, all_faulty, 0).FalseAlarmsPerThousand()));
}

TEST(ScoreStream, RefusesMismatchedInput) {
  const std::vector<bool> two = {false, true};
  const std::vector<bool> three = {false, true, true};
  EXPECT_THROW(ScoreStream(two, three, 0), InputError);
  EXPECT_THROW(ScoreStream(two, two, -1), InputError);
}

}  // namespace
}  // namespace repmon::monitor
