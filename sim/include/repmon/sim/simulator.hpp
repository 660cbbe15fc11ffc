#pragma once
// Runs one execution of a task on the plant: the controller at its sample rate, the integrator
// (fixed-step RK4 or CVODE) between samples, disturbances and noise from the execution's seed.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "repmon/sim/controller.hpp"
#include "repmon/sim/disturbances.hpp"
#include "repmon/sim/execution.hpp"
#include "repmon/sim/integrator_options.hpp"
#include "repmon/sim/model.hpp"
#include "repmon/sim/task.hpp"

namespace repmon::sim {

/// Everything that is fixed across the executions of a study.
struct SimulationSetup {
  PlantModel model = PlantModel::Default();    ///< the true plant
  PlantModel nominal = PlantModel::Default();  ///< what the controller's feedforward assumes
  ControllerParameters controller;
  DisturbanceParameters disturbances;
  IntegratorOptions integrator;
  PlantSwitches switches;
  double nominal_temperature = 30.0;  ///< feedforward friction temperature [deg C]
  int output_decimation = 2;          ///< record every k-th controller sample (2 kHz / 2 = 1 kHz)
  /// CVODE only: restart the integrator history at every sample, where the held torque jumps.
  bool reset_at_samples = false;

  bool IsValid(std::string* why) const;
  /// The plant's switches as an execution applies them: the torque ripple only where the
  /// disturbances turn it on too.
  PlantSwitches SwitchesInEffect() const;
};

/// The most controller samples one execution may have (2e8: 27.8 hours at 2 kHz). Checked before
/// anything is allocated.
inline constexpr double kMaxControllerSamples = 2e8;

/// What an Execution's recorded series take per recorded sample: the time and five joint series of
/// two doubles.
inline constexpr double kBytesPerRecordedSample = (1 + 5 * kJoints) * sizeof(double);

/// The conditions of one execution.
struct ExecutionConditions {
  double temperature = 30.0;
  Vector2 wear = Vector2::Zero();
  std::uint64_t seed = 0;
};

/// Controller samples between two looks at Simulate's stop flag (about 2 s of simulated time,
/// a few ms of wall time).
inline constexpr long kSamplesBetweenStopChecks = 4096;

/// What a caller watches and stops a run by, both looked at every kSamplesBetweenStopChecks
/// controller samples: when `stop` reads true the run ends with repmon::Interrupted; to
/// `samples_done` the run adds the controller samples it has advanced (each lane of a batch
/// counted), for a progress line during one long execution. Either may be null; a run's last
/// few thousand samples are not added.
struct RunControl {
  RunControl(const std::atomic<bool>* stop_flag = nullptr,  // NOLINT: a stop flag converts
             std::atomic<std::int64_t>* samples = nullptr)
      : stop(stop_flag), samples_done(samples) {}
  const std::atomic<bool>* stop;
  std::atomic<std::int64_t>* samples_done;
};

class ReferenceSamples;  // reference_samples.hpp

/// The controller samples of one execution: t_k = k / sample_rate from 0 to the reference's
/// duration. A double, since a huge duration exceeds every integer: callers compare it with
/// their limit before converting it.
double ControllerSampleCount(const SimulationSetup& setup, const Reference& reference);

/// Why one execution of task `task_name` cannot run at the setup's controller rate (more than
/// kMaxControllerSamples samples: its series are allocated up front), or "" when it can. The one
/// wording of that refusal, for the plant and for the commands that check it before any work.
std::string WhyTooManyControllerSamples(const SimulationSetup& setup, const std::string& task_name,
                                        const Reference& reference);

/// The samples one execution records (every output_decimation-th controller sample, the first
/// included): the rows of its series. A double for the same reason.
double RecordedSampleCount(const SimulationSetup& setup, const Reference& reference);

/// One execution. Checks `setup` first (repmon::InputError naming what is wrong); a solver that
/// fails on a valid setup is reported in the execution's status, not thrown, and so is a fixed
/// step that is unstable for the plant at these conditions (checked before the run). When
/// `control`'s stop flag reads true, the run ends with repmon::Interrupted within
/// kSamplesBetweenStopChecks samples: a single long execution answers SIGTERM too. `table`,
/// when given, is the table of `reference` under `setup` (TabulateReference), which the
/// execution reads instead of computing each sample; the result is the same to the bit.
Execution Simulate(const SimulationSetup& setup, const Task& task, const Reference& reference,
                   const ExecutionConditions& conditions, RunControl control = {},
                   const ReferenceSamples* table = nullptr);

/// The most memory the recorded series of one batch may take (256 MiB, about 12 minutes of a task
/// at the default 1 kHz output for a batch of four): executions of longer tasks are simulated one
/// at a time, so that batching never multiplies what a thread holds.
inline constexpr double kMaxBatchBytes = 256.0 * 1024.0 * 1024.0;

/// How many executions of `reference` under `setup` SimulateBatch advances together: four
/// (kBatchLanes) with the fixed-step method when their recorded series fit kMaxBatchBytes, else 1.
int BatchWidth(const SimulationSetup& setup, const Reference& reference);

/// Executions of one task under one setup at each of `conditions`, in order: each the same, to
/// the bit, as Simulate gives it alone. With the fixed-step method they are advanced BatchWidth at
/// a time (plant_kernel.hpp), which is where the batch is faster; CVODE's adaptive steps run one
/// after the other. Errors as Simulate's.
std::vector<Execution> SimulateBatch(const SimulationSetup& setup, const Task& task,
                                     const Reference& reference,
                                     const std::vector<ExecutionConditions>& conditions,
                                     RunControl control = {},
                                     const ReferenceSamples* table = nullptr);

/// Initial state at rest at the task's start: motor angles at the reference, arm sagging by the
/// gear deflection that holds gravity.
State RestState(const PlantModel& model, const Vector2& q_ref);

}  // namespace repmon::sim
