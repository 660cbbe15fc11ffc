// The repmon command-line program: one subcommand per job, one error line and exit code 2 for
// bad input.

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>

#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/errors.hpp"
#include "repmon/experiments/friction_command.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/run_command.hpp"
#include "repmon/experiments/simulate_command.hpp"

#ifndef REPMON_VERSION
#define REPMON_VERSION "unknown"
#endif

namespace {

using namespace repmon::experiments;

constexpr int kInputErrorExit = 2;

std::string FirstLine(const std::string& text) {
  const auto newline = text.find('\n');
  return newline == std::string::npos ? text : text.substr(0, newline);
}

void AddBandwidthOption(CLI::App& command, std::string& target) {
  command.add_option("--bandwidth", target, "normal | silverman | scott | sj | a positive value")
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"repmon: data-driven condition monitoring of machines that repeat the same work",
               "repmon"};
  app.set_version_flag("--version", std::string("repmon ") + REPMON_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  RunCommandArgs run;
  auto* run_cmd = app.add_subcommand(
      "run", "Run one of the paper's studies, or a sweep of one, from its config");
  run_cmd->add_option("config", run.config, "study config (JSON)")->required();
  run_cmd->add_option("--out", run.out, "output folder (default: results/<config name>)");
  run_cmd->add_option("--threads", run.threads, "threads (default: all cores)");
  run_cmd
      ->add_option("--case", run.case_index, "sweeps: run only case K (as listed by --list-cases)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_flag("!--no-figures", run.figures, "write the tables only, no PNG figures");
  run_cmd->add_flag("--list-cases", run.list_cases, "sweeps: print the planned cases and stop");
  run_cmd->footer(
      "A config with a \"sweep\" section runs a grid of cases; an interrupted sweep resumes\n"
      "when run again with the same --out. Exit codes: 0 done, 2 bad input, 3 some sweep\n"
      "cases failed, 130/143 stopped by SIGINT/SIGTERM.");

  SimulateCommandArgs simulate;
  auto* simulate_cmd =
      app.add_subcommand("simulate", "Simulate executions of tasks on the robot model, as CSV");
  simulate_cmd->add_option("config", simulate.config, "simulation config (JSON)")->required();
  simulate_cmd->add_option("--out", simulate.out, "output folder (must not exist)")->required();
  simulate_cmd->add_option("--threads", simulate.threads, "threads (default: all cores)");

  FrictionCommandArgs friction;
  auto* friction_cmd = app.add_subcommand(
      "friction", "Friction curves of the plant model over speed, wear, temperature and load");
  friction_cmd->add_option("--config", friction.config, "simulation config with a plant section");
  friction_cmd->add_option("--joint", friction.joint, "1 or 2")->capture_default_str();
  friction_cmd->add_option("--output", friction.output, "output CSV (default: stdout)");

  DensityCommandArgs density;
  auto* density_cmd = app.add_subcommand("density", "Kernel density estimate of a CSV column");
  density_cmd->add_option("--input", density.input, "CSV file with a header row")->required();
  density_cmd->add_option("--column", density.column, "column to use (default: first numeric)");
  AddBandwidthOption(*density_cmd, density.bandwidth);
  density_cmd->add_option("--grid-size", density.grid_size, "grid points")->capture_default_str();
  density_cmd->add_option("--range", density.range, "grid range LO:HI (default: covers the data)");
  density_cmd->add_option("--method", density.method, "binned | exact")->capture_default_str();
  density_cmd->add_option("--output", density.output, "output CSV (default: stdout)");

  DistanceCommandArgs distance;
  auto* distance_cmd =
      app.add_subcommand("distance", "Distance between the densities of two CSV columns");
  distance_cmd->add_option("--input", distance.input, "CSV file")->required();
  distance_cmd->add_option("--reference", distance.reference, "reference CSV file")->required();
  distance_cmd->add_option("--column", distance.column, "column (default: first numeric)");
  distance_cmd->add_option("--metric", distance.metric, "hellinger | kl | js | tv | bhattacharyya")
      ->capture_default_str();
  AddBandwidthOption(*distance_cmd, distance.bandwidth);
  distance_cmd->add_option("--grid-size", distance.grid_size, "grid points")->capture_default_str();

  CusumCommandArgs cusum;
  auto* cusum_cmd = app.add_subcommand("cusum", "One-sided CUSUM of a CSV column of increments");
  cusum_cmd->add_option("--input", cusum.input, "CSV file")->required();
  cusum_cmd->add_option("--column", cusum.column, "column (default: first numeric)");
  auto* drift_opt = cusum_cmd->add_option("--drift", cusum.drift, "drift nu");
  auto* nominal_opt =
      cusum_cmd->add_option("--nominal", cusum.nominal, "drift = mean + kappa sd of the first N");
  drift_opt->excludes(nominal_opt);
  cusum_cmd->add_option("--kappa", cusum.kappa, "kappa of the drift")->capture_default_str();
  cusum_cmd->add_option("--threshold", cusum.threshold, "alarm threshold h");
  cusum_cmd->add_option("--output", cusum.output, "output CSV (default: stdout)");

  MonitorCommandArgs mon;
  auto* monitor_cmd = app.add_subcommand(
      "monitor", "Monitor a long-format log of executions: distances, increments, CUSUM");
  monitor_cmd->add_option("--input", mon.input, "CSV log, one row per sample")->required();
  monitor_cmd->add_option("--value-column", mon.value_column, "monitored signal")->required();
  monitor_cmd->add_option("--group-column", mon.group_column, "execution id")->required();
  monitor_cmd->add_option("--speed-column", mon.speed_column, "speed, for the weighting");
  monitor_cmd->add_option("--weighting", mon.weighting, "sech-tanh[:ALPHA,BETA]");
  monitor_cmd->add_option("--nominal", mon.nominal, "nominal executions for the drift")
      ->capture_default_str();
  monitor_cmd->add_option("--kappa", mon.kappa, "kappa of the drift")->capture_default_str();
  monitor_cmd->add_option("--threshold", mon.threshold, "alarm threshold h");
  monitor_cmd->add_option("--metric", mon.metric, "hellinger | kl | js | tv | bhattacharyya")
      ->capture_default_str();
  AddBandwidthOption(*monitor_cmd, mon.bandwidth);
  monitor_cmd->add_option("--grid-size", mon.grid_size, "grid points")->capture_default_str();
  monitor_cmd->add_option("--output", mon.output, "output CSV (default: stdout)");

  // CLI11 reports a stray word as a missing subcommand; name the word instead.
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const auto* sub : app.get_subcommands({})) known = known || sub->get_name() == argv[1];
    if (!known) {
      std::cerr << "repmon: error: unknown command '" << argv[1] << "' (see repmon --help)"
                << std::endl;
      return kInputErrorExit;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << app.version() << std::endl;
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "repmon: error: " << FirstLine(e.what()) << " (see repmon --help)" << std::endl;
    return kInputErrorExit;
  }

  try {
    if (*run_cmd) return RunStudyCommand(run);
    if (*simulate_cmd) return RunSimulateCommand(simulate);
    if (*friction_cmd) return RunFrictionCommand(friction);
    if (*density_cmd) return RunDensityCommand(density);
    if (*distance_cmd) return RunDistanceCommand(distance);
    if (*cusum_cmd) return RunCusumCommand(cusum);
    if (*monitor_cmd) return RunMonitorCommand(mon);
  } catch (const InputError& e) {
    std::cerr << "repmon: error: " << FirstLine(e.what()) << std::endl;
    return kInputErrorExit;
  } catch (const Interrupted& e) {
    std::cerr << "repmon: stopped by a signal; nothing was written" << std::endl;
    return 128 + (InterruptSignal() == 0 ? 2 : InterruptSignal());
  } catch (const std::exception& e) {
    std::cerr << "repmon: internal error: " << FirstLine(e.what()) << std::endl;
    return 1;
  }
  return 0;
}
