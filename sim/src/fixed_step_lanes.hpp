#pragma once
// The fixed-step (RK4) path: executions of one task under one setup advanced together, a batch of
// up to kBatchLanes lanes at a time (plant_kernel.hpp says why a lane's numbers are its own).
// Internal to the simulator.

#include <atomic>
#include <vector>

#include "execution_loop.hpp"

namespace repmon::sim {

/// The executions at `conditions` (each a lane), in order, `width` (1 or kBatchLanes) at a time.
/// `setup.integrator.method` is kErk.
std::vector<Execution> SimulateFixedStep(const SimulationSetup& setup, const Task& task,
                                         const Reference& reference, const ExecutionPlan& plan,
                                         int width,
                                         const std::vector<ExecutionConditions>& conditions,
                                         const RunControl& control, const ReferenceSamples* table);

}  // namespace repmon::sim
