#include "repmon/sim/reference_samples.hpp"

#include "repmon/error.hpp"

namespace repmon::sim {

Vector2 SetupFeedforward(const SimulationSetup& setup, const ReferencePoint& point) {
  return setup.controller.feedforward
             ? FeedforwardTorque(setup.nominal, point, setup.nominal_temperature)
             : Vector2::Zero();
}

ReferenceSamples::ReferenceSamples(const SimulationSetup& setup, const Reference& reference) {
  std::string why;
  if (!setup.IsValid(&why)) throw InputError("simulation setup: " + why);
  const double count = ControllerSampleCount(setup, reference);
  if (!(count <= static_cast<double>(kMaxTabulatedSamples))) {
    throw InputError("a reference table holds at most " + std::to_string(kMaxTabulatedSamples) +
                     " samples");
  }
  const auto samples = static_cast<Eigen::Index>(count);
  points_.reserve(static_cast<std::size_t>(samples));
  feedforward_.reserve(static_cast<std::size_t>(samples));
  const double dt = 1.0 / setup.controller.sample_rate;
  for (Eigen::Index k = 0; k < samples; ++k) {
    // The same t_k, point and torque as Simulate's loop computes without a table.
    points_.push_back(reference.At(static_cast<double>(k) * dt));
    feedforward_.push_back(SetupFeedforward(setup, points_.back()));
  }
}

std::unique_ptr<const ReferenceSamples> TabulateReference(const SimulationSetup& setup,
                                                          const Reference& reference) {
  if (!(ControllerSampleCount(setup, reference) <= static_cast<double>(kMaxTabulatedSamples))) {
    return nullptr;
  }
  return std::make_unique<const ReferenceSamples>(setup, reference);
}

}  // namespace repmon::sim
