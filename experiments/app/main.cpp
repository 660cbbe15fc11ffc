// The repmon command-line program: one subcommand per job. Flags are parsed into typed
// arguments here (a bad one is answered before any file is read); errors from the library are
// printed as they come, on one line, with an exit code by their kind.

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "figures.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/config_docs.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/friction_command.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/run_command.hpp"
#include "repmon/experiments/score_command.hpp"
#include "repmon/experiments/simulate_command.hpp"
#include "repmon/experiments/weights_command.hpp"
#include "repmon/monitor/bandwidth.hpp"

#ifndef REPMON_VERSION
#define REPMON_VERSION "unknown"
#endif

namespace {

using namespace repmon::experiments;
namespace monitor = repmon::monitor;

constexpr int kInputErrorExit = 2;
constexpr int kSolverFailureExit = 4;
constexpr int kIoErrorExit = 5;

/// A message's first line, with any byte that is not printable UTF-8 shown as \xNN.
std::string FirstLine(const std::string& text) {
  return repmon::experiments::PrintableText(std::string_view(text).substr(0, text.find('\n')));
}

/// A flag whose text `parse` turns into a T (throwing repmon::InputError for bad text): CLI11
/// checks it while parsing, so its message is CLI11's "--flag: ..." line.
template <typename T>
CLI::Option* AddParsed(CLI::App& command, const std::string& name, T& target,
                       std::function<T(const std::string&)> parse, const std::string& help,
                       const std::string& default_text) {
  auto* option = command.add_option_function<std::string>(
      name, [&target, parse](const std::string& text) { target = parse(text); }, help);
  option->check(CLI::Validator(
      [parse](std::string& text) {
        try {
          parse(text);
          return std::string();
        } catch (const repmon::InputError& e) {
          return e.message();
        }
      },
      "", ""));
  if (!default_text.empty()) option->default_str(default_text);
  return option;
}

/// Every command that reads a log reads it through experiments::ReadTable, in any of its forms.
const std::string kLogForms =
    "CSV (or gzip/zstd of one), FILE.h5:/GROUP, FILE.mat[:VARIABLE], or a folder of .npy columns";

/// Rejects NaN and infinities in a number flag.
const CLI::Validator kFinite(
    [](std::string& text) {
      const double value = std::strtod(text.c_str(), nullptr);
      return std::isfinite(value) ? std::string() : "expected a finite number, found " + text;
    },
    "", "");

void AddBandwidth(CLI::App& command, monitor::BandwidthSpec& target) {
  AddParsed<monitor::BandwidthSpec>(command, "--bandwidth", target, monitor::ParseBandwidth,
                                    "normal | silverman | scott | sj | a positive value",
                                    target.ToString());
}

void AddMetric(CLI::App& command, monitor::Metric& target) {
  AddParsed<monitor::Metric>(command, "--metric", target, monitor::ParseMetric,
                             "hellinger | kl | js | tv | bhattacharyya | wasserstein | ks",
                             monitor::ToString(target));
}

constexpr const char* kIidArlMethods =
    "gamma (fitted to them) | empirical (their own distribution) | gaussian";
constexpr const char* kMonitorArlMethods =
    "resampled (the nominal executions resampled: consecutive increments as they are made) | "
    "gamma | empirical | gaussian (the nominal increments taken as i.i.d.)";

/// --arl N and --arl-method: the threshold designed for an in-control average run length.
CLI::Option* AddArl(CLI::App& command, std::optional<double>& arl, monitor::ArlMethod& method,
                    const char* methods) {
  auto* option = command
                     .add_option("--arl", arl,
                                 "design the threshold h for this in-control average run "
                                 "length (increments between false alarms) from the nominal "
                                 "increments")
                     ->check(CLI::Range(1.0 + 1e-9, 1e12));
  AddParsed<monitor::ArlMethod>(command, "--arl-method", method, monitor::ParseArlMethod, methods,
                                monitor::ToString(method));
  return option;
}

/// The resampled design's guarantee (Gandy-Kvaløy) and Monte Carlo settings.
void AddThresholdDesign(CLI::App& command, MonitorCommandArgs& mon) {
  auto* guarantee =
      command
          .add_option("--arl-guarantee", mon.arl_guarantee,
                      "with --arl: the probability that the in-control ARL given this "
                      "commissioning reaches the target (bootstrap over the nominal executions)")
          ->check(CLI::Range(1e-6, 1.0 - 1e-6));
  command
      .add_option("--arl-tolerance", mon.arl_tolerance,
                  "with --arl-guarantee: aim at (1 - this) x the target")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0 - 1e-9))
      ->needs(guarantee);
  command
      .add_option("--bootstrap-replicates", mon.bootstrap_replicates,
                  "the guarantee's bootstrap replicates")
      ->capture_default_str()
      ->check(CLI::Range(10L, monitor::kMaxBootstrapReplicates))
      ->needs(guarantee);
  command
      .add_option("--design-paths", mon.design_paths,
                  "in-control paths the resampled design simulates (its ARL's relative error is "
                  "about 1/sqrt of this)")
      ->capture_default_str()
      ->check(CLI::Range(2L, monitor::kMaxDesignPaths));
  command
      .add_option("--design-neighbours", mon.design_neighbours,
                  "the resampled design draws each execution's successor among those at most "
                  "this far from it in commissioning order; 0: among all (default: chosen per "
                  "task from the commissioning; all with --arl-guarantee)")
      ->check(CLI::Range(0L, std::numeric_limits<long>::max()));
}

void AddDelimiter(CLI::App& command, CsvDelimiter& target) {
  AddParsed<CsvDelimiter>(command, "--delimiter", target, ParseCsvDelimiter,
                          "auto | , | ; | tab (auto: the most frequent in the header line)",
                          ToString(target));
}

void AddMissing(CLI::App& command, MissingCells& target) {
  AddParsed<MissingCells>(command, "--missing", target, ParseMissingCells,
                          "error | skip: a row whose value is empty, NA, N/A, NaN, null or None "
                          "(any case) is an error or left out",
                          ToString(target));
}

void AddSummary(CLI::App& command, std::string& target) {
  command.add_option("--summary", target,
                     "write the run's parameters to this JSON file (default: one line on stderr)");
}

/// "auto" (monitor::kAutoGridSize) or a count of points in the grid's bounds.
long ParseGridSize(const std::string& text) {
  if (text == "auto") return monitor::kAutoGridSize;
  long points = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), points);
  if (error != std::errc() || end != text.data() + text.size() || points < monitor::kMinGridSize ||
      points > monitor::kMaxGridSize) {
    throw repmon::InputError("expected auto or " + std::to_string(monitor::kMinGridSize) + " to " +
                             std::to_string(monitor::kMaxGridSize) + " points, found '" + text +
                             "'");
  }
  return points;
}

const std::string kGridSizeHelpWithTwoColumns =
    "grid points (default " + std::to_string(monitor::kDefaultGridSize) +
    "), or auto: from there up by powers of two until the narrowest bandwidth spans 4 steps; two "
    "columns (a,b): points per axis (default " +
    std::to_string(monitor::kDefaultGrid2DSize) + ")";

void AddGridSize(CLI::App& command, std::optional<long>& target, const std::string& help) {
  AddParsed<std::optional<long>>(
      command, "--grid-size", target,
      [](const std::string& text) { return std::optional(ParseGridSize(text)); }, help, "");
}

CLI::App* AddRun(CLI::App& app, RunCommandArgs& run, bool& no_figures) {
  auto* cmd = app.add_subcommand(
      "run", "Run one of the paper's studies, or a sweep of one, from its config");
  cmd->add_option("config", run.config, "study config (JSON)")->required();
  cmd->add_option("--out", run.out, "output folder (default: results/<config name>)");
  cmd->add_option("--threads", run.threads, "threads (default: all cores)");
  cmd->add_option("--case", run.case_index, "sweeps: run only case K (as listed by --list-cases)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--no-figures", no_figures, "write the tables only, no PNG figures");
  cmd->add_flag("--list-cases", run.list_cases, "sweeps: print the planned cases and stop");
  cmd->add_flag("--quiet", run.quiet,
                "no progress lines (otherwise one at least every 10 s of a long phase)");
  cmd->add_option_function<double>(
         "--memory-limit",
         [&run](double gib) { run.memory_limit_bytes = gib * static_cast<double>(1ull << 30); },
         "GiB a study (each sweep case) may keep of its executions")
      ->default_str(FormatNumber(kDefaultStudyMemoryBytes / (1ull << 30)))
      ->check(CLI::Range(1.0 / 1024.0, kMaxStudyMemoryBytes / (1ull << 30)));
  cmd->footer(
      "A config with a \"sweep\" section runs a grid of cases; an interrupted sweep resumes\n"
      "when run again with the same --out. Exit codes: 0 done, 2 bad input, 3 some sweep\n"
      "cases failed, 4 a solver failed, 5 a file could not be written, 130/143 stopped by\n"
      "SIGINT/SIGTERM.");
  return cmd;
}

CLI::App* AddSimulate(CLI::App& app, SimulateCommandArgs& simulate) {
  auto* cmd = app.add_subcommand("simulate", "Simulate executions of tasks on the robot model");
  cmd->add_option("config", simulate.config, "simulation config (JSON)")->required();
  cmd->add_option("--out", simulate.out, "output folder (must not exist)")->required();
  cmd->add_option("--threads", simulate.threads, "threads (default: all cores)");
  cmd->add_option("--max-rows", simulate.max_rows,
                  "most rows the executions may record (all are kept until written, ~250 B each)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, kMaxSimulateRows));
  AddParsed<std::vector<SimulateColumn>>(
      *cmd, "--columns", simulate.columns, ParseSimulateColumns,
      "the columns to write, comma-separated, in this order (default: all)", "");
  AddParsed<SimulateFormat>(*cmd, "--format", simulate.format, ParseSimulateFormat,
                            "csv: executions.csv; npy: one <column>.npy per column (numpy.load)",
                            ToString(simulate.format));
  cmd->add_flag("--quiet", simulate.quiet,
                "no progress lines on stderr (the executions done, the controller samples of a "
                "long execution); errors and warnings still");
  return cmd;
}

CLI::App* AddFriction(CLI::App& app, FrictionCommandArgs& friction) {
  auto* cmd = app.add_subcommand(
      "friction", "Friction curves of the plant model over speed, wear, temperature and load");
  cmd->add_option("--config", friction.config, "simulation config with a plant section");
  cmd->add_option("--joint", friction.joint, "1 or 2")->capture_default_str();
  cmd->add_option("--output", friction.output, "output CSV (default: stdout)");
  return cmd;
}

CLI::App* AddDensity(CLI::App& app, DensityCommandArgs& density) {
  auto* cmd = app.add_subcommand("density", "Kernel density estimate of a CSV column");
  cmd->add_option("--input", density.input, "table: " + kLogForms)->required();
  cmd->add_option("--column", density.column,
                  "column to use (default: first numeric), or two, a,b: a 2-D estimate");
  AddDelimiter(*cmd, density.delimiter);
  AddMissing(*cmd, density.missing);
  AddBandwidth(*cmd, density.bandwidth);
  AddParsed<std::optional<monitor::Bandwidth2D>>(
      *cmd, "--bandwidths", density.bandwidths,
      [](const std::string& text) { return std::optional(ParseBandwidthPair(text)); },
      "two columns: the bandwidths HX,HY (default: the normal reference rule per axis)", "");
  AddGridSize(*cmd, density.grid_size, kGridSizeHelpWithTwoColumns);
  AddParsed<std::optional<std::pair<double, double>>>(
      *cmd, "--range", density.range,
      [](const std::string& text) { return std::optional(ParseRange(text)); },
      "grid range LO:HI (default: covers the data)", "");
  AddParsed<monitor::DensityMethod>(*cmd, "--method", density.method, monitor::ParseDensityMethod,
                                    "binned | exact", monitor::ToString(density.method));
  cmd->add_option("--output", density.output, "output CSV (default: stdout)");
  AddSummary(*cmd, density.summary);
  return cmd;
}

CLI::App* AddDistance(CLI::App& app, DistanceCommandArgs& distance) {
  auto* cmd = app.add_subcommand("distance", "Distance between the densities of two CSV columns");
  cmd->add_option("--input", distance.input, "table: " + kLogForms)->required();
  cmd->add_option("--reference", distance.reference, "reference table, in the same forms")
      ->required();
  cmd->add_option("--column", distance.column,
                  "column (default: first numeric), or two, a,b: between 2-D estimates");
  AddDelimiter(*cmd, distance.delimiter);
  AddMissing(*cmd, distance.missing);
  AddParsed<DistanceFormat>(
      *cmd, "--format", distance.format,
      [](const std::string& text) {
        if (text == "json") return DistanceFormat::kJson;
        if (text == "csv") return DistanceFormat::kCsv;
        throw repmon::InputError("expected json or csv, found '" + text + "'");
      },
      "json | csv (a header and one row)", "json");
  cmd->add_option("--output", distance.output, "output file (default: stdout)");
  AddMetric(*cmd, distance.metric);
  AddBandwidth(*cmd, distance.bandwidth);
  AddGridSize(*cmd, distance.grid_size, kGridSizeHelpWithTwoColumns);
  return cmd;
}

CLI::App* AddCusum(CLI::App& app, CusumCommandArgs& cusum) {
  auto* cmd = app.add_subcommand("cusum", "One-sided CUSUM of a CSV column of increments");
  cmd->add_option("--input", cusum.input, "table: " + kLogForms)->required();
  cmd->add_option("--column", cusum.column, "column (default: first numeric)");
  AddDelimiter(*cmd, cusum.delimiter);
  AddMissing(*cmd, cusum.missing);
  auto* drift = cmd->add_option("--drift", cusum.drift, "drift nu")->check(kFinite);
  auto* nominal = cmd->add_option(
      "--nominal", cusum.nominal,
      "executions, as in `monitor`: drift = mean + kappa sd of the first N - 1 increments");
  auto* nominal_increments =
      cmd->add_option("--nominal-increments", cusum.nominal_increments,
                      "the same counted in increments: drift from the first M");
  drift->excludes(nominal)->excludes(nominal_increments);
  nominal->excludes(nominal_increments);
  cmd->add_option("--kappa", cusum.kappa, "kappa of the drift")
      ->capture_default_str()
      ->check(kFinite);
  auto* threshold =
      cmd->add_option("--threshold", cusum.threshold, "alarm threshold h")->check(kFinite);
  AddArl(*cmd, cusum.arl, cusum.arl_method, kIidArlMethods)->excludes(threshold);
  cmd->add_flag("--reset-after-alarm", cusum.reset_after_alarm,
                "restart the CUSUM from 0 after each alarm");
  cmd->add_option("--output", cusum.output, "output CSV (default: stdout)");
  AddSummary(*cmd, cusum.summary);
  return cmd;
}

CLI::App* AddMonitor(CLI::App& app, MonitorCommandArgs& mon) {
  auto* cmd =
      app.add_subcommand("monitor", "Monitor a log of executions: distances, increments, CUSUM");
  cmd->add_option("--input", mon.input, "log: " + kLogForms)->required();
  AddParsed<LogLayout>(
      *cmd, "--layout", mon.layout, ParseLogLayout,
      "long (one row per sample) | wide (one row per execution: the id column, then its samples "
      "in every other column but the --keep ones)",
      ToString(mon.layout));
  cmd->add_option("--value-column", mon.value_column,
                  "monitored signal (long layout: required); two, a,b: their joint density (2-D)");
  cmd->add_option("--group-column", mon.group_column, "execution id")->required();
  cmd->add_option("--speed-column", mon.speed_column, "speed, for the weighting");
  cmd->add_option("--task-column", mon.task_column,
                  "each execution's task: a reference, nominal executions and drift per task, "
                  "increments between executions of the same task, one CUSUM");
  AddDelimiter(*cmd, mon.delimiter);
  AddMissing(*cmd, mon.missing);
  AddParsed<std::optional<monitor::SechTanhWeighting>>(
      *cmd, "--weighting", mon.weighting,
      [](const std::string& text) { return std::optional(monitor::ParseSechTanh(text)); },
      "sech-tanh[:ALPHA,BETA]", "")
      ->excludes(cmd->add_option("--weighting-file", mon.weighting_file,
                                 "fit.json written by `repmon weights`: its fitted weighting"));
  cmd->add_option("--skip", mon.skip,
                  "leading executions (warm-up) left out of everything, the reference included")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--nominal", mon.nominal,
                  "executions (after the skipped ones) whose increments set the drift")
      ->capture_default_str();
  AddParsed<monitor::ReferenceKind>(
      *cmd, "--reference", mon.reference, monitor::ParseReferenceKind,
      "first | pooled (pooled: the density of the nominal executions' samples together)",
      monitor::ToString(mon.reference));
  AddParsed<monitor::DegeneratePolicy>(
      *cmd, "--on-degenerate", mon.on_degenerate, monitor::ParseDegeneratePolicy,
      "error | skip: an execution with < 2 samples or all equal stops the run, or gets a row "
      "with a note and is left out",
      monitor::ToString(mon.on_degenerate));
  cmd->add_option("--kappa", mon.kappa, "kappa of the drift")
      ->capture_default_str()
      ->check(kFinite);
  auto* threshold =
      cmd->add_option("--threshold", mon.threshold, "alarm threshold h")->check(kFinite);
  AddArl(*cmd, mon.arl, mon.arl_method, kMonitorArlMethods)->excludes(threshold);
  AddThresholdDesign(*cmd, mon);
  cmd->add_flag("--reset-after-alarm", mon.reset_after_alarm,
                "restart the CUSUM from 0 after each alarm (an acknowledged alarm, or counting "
                "false alarms)");
  AddMetric(*cmd, mon.metric);
  AddBandwidth(*cmd, mon.bandwidth);
  AddGridSize(*cmd, mon.grid_size, kGridSizeHelpWithTwoColumns);
  AddParsed<monitor::GridPolicy>(
      *cmd, "--grid-policy", mon.grid_policy, monitor::ParseGridPolicy,
      "commissioning | look-ahead: each task's grid from its nominal executions, widened (what "
      "an online monitor knows: offline figures equal online ones), or covering the whole log",
      monitor::ToString(mon.grid_policy));
  cmd->add_option("--state", mon.state,
                  "STATE.json: go on from it when it exists (this log holds the executions that "
                  "follow), and write where the monitor stands to it");
  cmd->add_option("--stream-column", mon.stream_column,
                  "one independent monitor per value of this column (machine, joint, station): "
                  "its own skip, nominal executions, grid, drift, threshold and CUSUM; its rows "
                  "may interleave with other streams'; the output starts with this column");
  AddParsed<ShortStreamPolicy>(
      *cmd, "--on-short-stream", mon.on_short_stream, ParseShortStreamPolicy,
      "error | skip: a stream with fewer executions than --skip plus --nominal stops the run, or "
      "is left out with a note",
      ToString(mon.on_short_stream));
  AddParsed<StreamDesign>(*cmd, "--design", mon.design, ParseStreamDesign,
                          "per-stream | pooled: each stream's drift and threshold from its own "
                          "nominal executions, or from those of all streams together (alike "
                          "streams, few executions each)",
                          ToString(mon.design));
  cmd->add_option("--threads", mon.threads, "streams monitored at once (the same output for any)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--block-rows", mon.block_rows,
                  "rows read at a time from a long log of one value column (memory follows "
                  "it, not the log; the same output for any)")
      ->check(CLI::Range(std::size_t{1}, kMaxBlockRows));
  cmd->add_flag("--quiet", mon.quiet,
                "no progress lines on stderr (a threshold design that runs for seconds); errors "
                "and warnings still");
  cmd->add_option("--where", mon.where,
                  "COL=V1[,V2...]: keep only the rows whose COL is one of the values (numbers "
                  "compare as numbers); repeatable, every condition must hold; before anything "
                  "else (--skip and --nominal count kept executions)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->expected(1);
  cmd->add_option("--keep", mon.keep,
                  "columns to carry through (comma-separated): each execution's first value")
      ->delimiter(',');
  cmd->add_option("--output", mon.output, "output CSV (default: stdout)");
  AddSummary(*cmd, mon.summary);
  return cmd;
}

CLI::App* AddScore(CLI::App& app, ScoreCommandArgs& score) {
  auto* cmd = app.add_subcommand(
      "score", "Score a monitor's alarms against labels: false alarms, delays, ROC areas");
  cmd->add_option("--input", score.input,
                  "the output of `repmon monitor`, the label carried by --keep")
      ->required();
  AddDelimiter(*cmd, score.delimiter);
  cmd->add_option("--stream-column", score.stream_column, "one stream per value (as monitor's)");
  auto* label = cmd->add_option("--label-column", score.label_column,
                                "the label that says what is faulty, with --fault-values");
  auto* values = cmd->add_option("--fault-values", score.fault_values,
                                 "label values of faulty executions (text, or numbers)")
                     ->delimiter(',');
  cmd->add_option("--fault-if", score.fault_if,
                  "instead: COL>=X, COL>X, COL<=X, COL<X or COL=V1,V2")
      ->excludes(label)
      ->excludes(values);
  cmd->add_option("--within", score.within,
                  "an alarm up to K executions after the first faulty one detects it")
      ->capture_default_str();
  cmd->add_option("--statistic-column", score.statistic_column,
                  "the raw statistic of the ROC (default: increment, else distance_to_reference)");
  cmd->add_option("--output", score.output, "per-stream table (default: stdout)");
  cmd->add_option("--executions", score.executions,
                  "FILE: each execution as scored (stream, position, faulty, alarm, cusum), for "
                  "scripts/plot_score.py");
  AddSummary(*cmd, score.summary);
  return cmd;
}

CLI::App* AddWeights(CLI::App& app, WeightsCommandArgs& w, bool& no_figures) {
  auto* cmd = app.add_subcommand(
      "weights", "Discriminant weights and the sech-tanh fit from a labelled log of executions");
  cmd->add_option("--input", w.input, "log, one row per sample: " + kLogForms)->required();
  cmd->add_option("--value-column", w.value_column, "monitored signal")->required();
  cmd->add_option("--speed-column", w.speed_column, "speed [rad/s]")->required();
  cmd->add_option("--group-column", w.group_column, "execution id")->required();
  AddDelimiter(*cmd, w.delimiter);
  cmd->add_option("--class-column", w.class_column, "0 fault-free, 1 faulty (or see --fault-class)")
      ->required();
  cmd->add_option("--fault-class", w.fault_class,
                  "the class column's value of the faulty executions (the other value: "
                  "fault-free)");
  monitor::WorstCaseOptions& bins = w.options.bins;
  cmd->add_option("--speed-bins", bins.bins, "speed bins")
      ->capture_default_str()
      ->check(CLI::Range(1L, kMaxSpeedBins));
  AddParsed<std::pair<double, double>>(
      *cmd, "--speed-range", w.speed_range, ParseRange, "speed range LO:HI [rad/s]",
      FormatNumber(w.speed_range.first) + ":" + FormatNumber(w.speed_range.second));
  cmd->add_option("--min-samples-per-bin", bins.min_samples_per_bin,
                  "fewer samples (per class) leave a bin out")
      ->capture_default_str()
      ->check(CLI::Range(1L, 1000000000L));
  AddParsed<monitor::WeightCriterion>(*cmd, "--criterion", w.options.criterion, ParseCriterion,
                                      "fisher | mean-difference",
                                      CriterionName(w.options.criterion));
  AddParsed<WeightStatistics>(*cmd, "--statistics", w.options.statistics, ParseStatistics,
                              "auto | synchronised | binned (auto: synchronised when all "
                              "executions have one length)",
                              StatisticsName(w.options.statistics));
  cmd->add_option("--output-dir", w.output_dir,
                  "folder to create for weights.csv, fit.json and weights.png")
      ->required();
  cmd->add_flag("--no-figures", no_figures, "skip weights.png");
  return cmd;
}

/// CLI11 reports a stray word as a missing subcommand; name the word instead.
bool IsUnknownCommand(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  for (const auto* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return false;
  }
  std::cerr << "repmon: error: unknown command '" << argv[1] << "' (see repmon --help)"
            << std::endl;
  return true;
}

int ExitCodeOf(const repmon::Error& e) {
  switch (e.kind()) {
    case repmon::ErrorKind::kBadInput:
      return kInputErrorExit;
    case repmon::ErrorKind::kSolverFailure:
      return kSolverFailureExit;
    case repmon::ErrorKind::kIo:
      return kIoErrorExit;
    case repmon::ErrorKind::kInterrupted:
      return 128 + (InterruptSignal() == 0 ? 2 : InterruptSignal());
    case repmon::ErrorKind::kInternal:
      break;
  }
  return 1;
}

/// Runs `command`, printing any error on one line.
int Guarded(const std::function<int()>& command) {
  try {
    return command();
  } catch (const repmon::Interrupted&) {
    std::cerr << "repmon: stopped by a signal; nothing was written" << std::endl;
    return 128 + (InterruptSignal() == 0 ? 2 : InterruptSignal());
  } catch (const repmon::Error& e) {
    const bool internal = e.kind() == repmon::ErrorKind::kInternal;
    std::cerr << "repmon: " << (internal ? "internal error: " : "error: ") << FirstLine(e.what())
              << std::endl;
    return ExitCodeOf(e);
  } catch (const std::exception& e) {
    std::cerr << "repmon: internal error: " << FirstLine(e.what()) << std::endl;
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG, which is reported and
  // cleaned up as a full disk is, instead of the signal killing the program mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"repmon: data-driven condition monitoring of machines that repeat the same work",
               "repmon"};
  app.set_version_flag("--version", std::string("repmon ") + REPMON_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  RunCommandArgs run;
  bool no_figures = false;
  SimulateCommandArgs simulate;
  FrictionCommandArgs friction;
  DensityCommandArgs density;
  DistanceCommandArgs distance;
  CusumCommandArgs cusum;
  MonitorCommandArgs mon;
  WeightsCommandArgs weights;
  ScoreCommandArgs score;
  auto* run_cmd = AddRun(app, run, no_figures);
  auto* simulate_cmd = AddSimulate(app, simulate);
  auto* friction_cmd = AddFriction(app, friction);
  auto* density_cmd = AddDensity(app, density);
  auto* distance_cmd = AddDistance(app, distance);
  auto* cusum_cmd = AddCusum(app, cusum);
  auto* monitor_cmd = AddMonitor(app, mon);
  auto* weights_cmd = AddWeights(app, weights, no_figures);
  auto* score_cmd = AddScore(app, score);
  auto* docs_cmd = app.add_subcommand(
      "config-docs", "Print every config key with its default and meaning (markdown tables)");

  if (IsUnknownCommand(app, argc, argv)) return kInputErrorExit;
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
  if (!no_figures) run.draw_figures = repmon::app::DrawFigures;
  if (!no_figures) weights.draw_figures = repmon::app::DrawFigures;
  return Guarded([&]() {
    if (*run_cmd) return RunStudyCommand(run);
    if (*simulate_cmd) return RunSimulateCommand(simulate);
    if (*friction_cmd) return RunFrictionCommand(friction);
    if (*density_cmd) return RunDensityCommand(density);
    if (*distance_cmd) return RunDistanceCommand(distance);
    if (*cusum_cmd) return RunCusumCommand(cusum);
    if (*monitor_cmd) return RunMonitorCommand(mon);
    if (*weights_cmd) return RunWeightsCommand(weights);
    if (*score_cmd) return RunScoreCommand(score);
    if (*docs_cmd) std::cout << ConfigKeyTables();
    return 0;
  });
}
