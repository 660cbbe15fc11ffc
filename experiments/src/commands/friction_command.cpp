#include <sstream>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/friction_command.hpp"
#include "repmon/experiments/sim_config.hpp"

namespace repmon::experiments {

int RunFrictionCommand(const FrictionCommandArgs& args) {
  CheckOutputFile(args.output, {args.config});
  sim::SimulationSetup setup;
  if (args.joint != 1 && args.joint != 2) {
    throw InputError("expected 1 or 2", ErrorPlace::Parameter("--joint"));
  }
  if (!args.config.empty()) setup = LoadSimulateConfig(args.config).simulation.setup;
  const sim::FrictionParameters& friction = setup.model.friction[args.joint - 1];
  // The grid of the paper's Fig. 1: wear levels at one condition, and two temperatures by two
  // loads without wear; every combination is written, the plots pick what they need.
  const double wears[] = {0.0, 10.0, 20.0, 35.0, 50.0};
  const double temperatures[] = {30.0, 33.0, 50.0, 70.0, 80.0};
  const double loads[] = {0.01, 0.3, 0.7};
  std::ostringstream out;
  out << "speed,wear,temperature,load,friction\n";
  for (double wear : wears) {
    for (double temperature : temperatures) {
      for (double load : loads) {
        for (int v = 0; v <= 300; ++v) {
          const double speed = v;
          out << v << ',' << FormatNumber(wear) << ',' << FormatNumber(temperature) << ','
              << FormatNumber(load) << ','
              << FormatNumber(sim::Friction(friction, speed, load, temperature, wear)) << '\n';
        }
      }
    }
  }
  WriteTextAtomically(args.output, out.str());
  return 0;
}

}  // namespace repmon::experiments
