#pragma once
// The commands that run the monitoring method on a user's own CSV data. Their arguments are
// typed: the program parses flags into these (enumerations and bandwidth rules included), so
// that a bad flag is answered before any file is read.

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/table_blocks.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/pipeline.hpp"
#include "repmon/monitor/pooled_design.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

struct DensityCommandArgs {
  std::string input;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  MissingCells missing = MissingCells::kError;  ///< kNaN: rows with a missing value left out
  /// Empty: the first numeric column. "a,b": a 2-D estimate of the pairs of columns a and b
  /// (rows missing either left out with kNaN).
  std::string column;
  /// 1-D; in 2-D only the default, the normal reference rule (Scott's, per axis), is meant.
  monitor::BandwidthSpec bandwidth;
  std::optional<monitor::Bandwidth2D> bandwidths;  ///< 2-D only: the two bandwidths given
  /// Points (per axis in 2-D); default monitor::kDefaultGridSize, in 2-D kDefaultGrid2DSize.
  std::optional<long> grid_size;
  std::optional<std::pair<double, double>> range;  ///< empty: covering the data
  monitor::DensityMethod method = monitor::DensityMethod::kBinned;
  std::string output;   ///< empty: standard output
  std::string summary;  ///< the estimate's parameters as JSON; empty: one line on stderr
};

/// How `repmon distance` writes its one result: a JSON object, or a CSV header and row.
enum class DistanceFormat { kJson, kCsv };

struct DistanceCommandArgs {
  std::string input;
  std::string reference;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;  ///< of both files
  MissingCells missing = MissingCells::kError;   ///< kNaN: rows with a missing value left out
  /// Empty: the first numeric column. "a,b": between 2-D estimates of the pairs (the overlap
  /// metrics only, the normal reference rule per axis).
  std::string column;
  monitor::Metric metric = monitor::Metric::kHellinger;
  monitor::BandwidthSpec bandwidth;
  /// Points (per axis in 2-D); default monitor::kDefaultGridSize, in 2-D kDefaultGrid2DSize.
  std::optional<long> grid_size;
  DistanceFormat format = DistanceFormat::kJson;
  std::string output;  ///< empty: standard output
};

struct CusumCommandArgs {
  std::string input;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  MissingCells missing = MissingCells::kError;  ///< kNaN: rows with a missing value left out
  std::string column;
  std::optional<double> drift;
  /// Executions, as in `monitor`: the increments between them (one fewer) set the drift.
  std::optional<long> nominal;
  std::optional<long> nominal_increments;  ///< the same, counted in increments
  double kappa = 3.0;
  std::optional<double> threshold;
  /// Needs a nominal count: the threshold designed from the nominal increments.
  std::optional<double> arl;
  /// Increments alone do not say which executions they came from: the i.i.d. designs only.
  monitor::ArlMethod arl_method = monitor::ArlMethod::kGamma;
  bool reset_after_alarm = false;  ///< restart the CUSUM from 0 after each alarm
  std::string output;
  std::string summary;  ///< drift and threshold as JSON; empty: one line on stderr
};

/// How a log lays out its samples.
enum class LogLayout {
  kLong,  ///< one row per sample: a value column and an execution column (what simulate writes)
  kWide,  ///< one row per execution: an id column, the samples in every other column
};

/// "long" or "wide"; InputError otherwise.
LogLayout ParseLogLayout(const std::string& text);
std::string ToString(LogLayout layout);

/// What `repmon monitor --stream-column` does with a stream too short to commission.
enum class ShortStreamPolicy { kError, kSkip };
/// "error" or "skip"; InputError otherwise.
ShortStreamPolicy ParseShortStreamPolicy(const std::string& text);
std::string ToString(ShortStreamPolicy policy);

/// Where `repmon monitor --stream-column` takes each stream's drift and threshold from.
enum class StreamDesign {
  kPerStream,  ///< each stream's own nominal executions
  kPooled,     ///< those of all streams together (monitor/pooled_design.hpp)
};
/// "per-stream" or "pooled"; InputError otherwise.
StreamDesign ParseStreamDesign(const std::string& text);
std::string ToString(StreamDesign design);

struct MonitorCommandArgs {
  std::string input;
  LogLayout layout = LogLayout::kLong;
  CsvDelimiter delimiter = CsvDelimiter::kAuto;
  MissingCells missing = MissingCells::kError;  ///< kNaN: rows with a missing value left out
  /// Long layout only (a wide log's samples are its other columns); two names "a,b": each
  /// execution's pairs (a, b) through a 2-D estimate (offline, no weighting).
  std::string value_column;
  std::string group_column;  ///< the execution (long) or id (wide) column
  std::string speed_column;  ///< long layout only
  /// Each execution's task: every task gets its own reference, drift and increments (Sec. 3.2).
  std::string task_column;
  std::optional<monitor::SechTanhWeighting> weighting;  ///< needs speed_column
  std::string weighting_file;  ///< a fit.json of `repmon weights`; needs speed_column
  long skip = 0;               ///< leading executions left out of everything (warm-up)
  long nominal = 5;            ///< executions (after the skipped) whose increments set the drift
  monitor::ReferenceKind reference = monitor::ReferenceKind::kFirst;
  /// kSkip: an execution without spread (or < 2 samples) gets a row with a note instead of
  /// stopping the run.
  monitor::DegeneratePolicy on_degenerate = monitor::DegeneratePolicy::kError;
  double kappa = 3.0;
  std::optional<double> threshold;
  std::optional<double> arl;  ///< design the threshold for this in-control run length instead
  monitor::ArlMethod arl_method = monitor::PipelineOptions().arl_method;
  /// The resampled design's guarantee, tolerance, replicates and paths (PipelineOptions').
  std::optional<double> arl_guarantee;
  double arl_tolerance = 0.0;
  long bootstrap_replicates = monitor::kDefaultBootstrapReplicates;
  long design_paths = monitor::kDefaultDesignPaths;
  std::optional<long> design_neighbours;  ///< PipelineOptions' (empty: chosen per task)
  /// --where COL=V1[,V2...]: only the rows that meet every one are read (row_filter.hpp).
  std::vector<std::string> where;
  /// --stream-column: one independent monitor per value of this column (a machine, joint or
  /// station), its rows anywhere in the log; empty: the log is one stream.
  std::string stream_column;
  /// A stream with fewer executions than skip + nominal: stop the run (kError), or leave it out
  /// with a note (kSkip).
  ShortStreamPolicy on_short_stream = ShortStreamPolicy::kError;
  StreamDesign design = StreamDesign::kPerStream;
  int threads = 1;  ///< streams monitored at once
  /// Rows read at a time when the log goes through in blocks (monitor_blocks.hpp): memory
  /// follows this, not the log.
  std::size_t block_rows = kDefaultBlockRows;
  bool reset_after_alarm = false;  ///< restart the CUSUM from 0 after each alarm
  bool quiet = false;              ///< no progress lines (a long threshold design's)
  monitor::BandwidthSpec bandwidth;
  /// Empty: kDefaultGridSize, or with two value columns kDefaultGrid2DSize points per axis.
  std::optional<long> grid_size;
  monitor::GridPolicy grid_policy = monitor::GridPolicy::kCommissioning;
  monitor::Metric metric = monitor::Metric::kHellinger;
  std::string output;
  std::string summary;  ///< the run's parameters (drift, threshold, reference, ...) as JSON
  /// Online monitoring: read to go on from (when it exists) and rewritten with where it stands.
  std::string state;
  std::vector<std::string> keep;  ///< columns carried through: each execution's first value
};

/// Reads a command's input CSV keeping only `columns` (all when empty; with an empty name among
/// them, all too: the first numeric column is to be found); says on stderr which delimiter
/// kAuto found when it is not ','.
CsvTable ReadInputCsv(const std::string& path, std::vector<std::string> columns,
                      CsvDelimiter delimiter);

/// With `asked` kAuto, says on stderr which delimiter `found` in `path` when it is not ','.
void NoteDetectedDelimiter(const std::string& path, CsvDelimiter asked, CsvDelimiter found);

/// CheckOutputFile for a command's output and its summary file, which must differ.
void CheckOutputFiles(const std::string& output, const std::string& summary,
                      const std::vector<std::filesystem::path>& inputs);

/// The threshold and how it was chosen, as the summaries of cusum and monitor give them:
/// "threshold" (null without one) and "threshold_design" ({"arl", "method"}, null when given).
/// The monitor's threshold design in the summary: how it was designed, its Monte Carlo error,
/// the guarantee, and the commissioning diagnostics (one per task, named by `task_names`).
void AddThresholdReport(nlohmann::ordered_json& summary, const monitor::ThresholdReport& report,
                        const std::vector<std::string>& task_names);

/// A pooled design's summary entry (`pooled_design`: per task its streams, increments, drift and
/// level test; the threshold and how it was designed), and its warnings on `warnings`: streams
/// whose levels differ, a commissioning that trends. The CLI's and the Python module's.
nlohmann::ordered_json PooledDesignJson(const monitor::PooledDesign& design,
                                        std::ostream& warnings);

/// One line per task whose commissioning statistic trends, on `out` (stderr by default).
void WarnIfCommissioningTrends(const monitor::ThresholdReport& report,
                               const std::vector<std::string>& task_names,
                               std::ostream& out = std::cerr);

void AddThreshold(nlohmann::ordered_json& summary, const std::optional<double>& threshold,
                  const std::optional<double>& arl, monitor::ArlMethod method);
/// The same for a note: ", threshold H designed for ARL N (METHOD)" (empty without threshold).
std::string ThresholdNote(const std::optional<double>& threshold, const std::optional<double>& arl,
                          monitor::ArlMethod method);

/// Warns on stderr when the narrowest bandwidth spans fewer than kMinStepsPerBandwidth grid steps
/// (results then move with --grid-size).
void WarnIfGridTooCoarse(double narrowest_bandwidth_in_steps, const monitor::Grid& grid,
                         std::ostream& out = std::cerr);

/// Writes `summary` (the run's parameters) to `summary_path`, or, when that is empty, `note` (the
/// same in one line) to stderr.
void ReportRun(const std::string& summary_path, const nlohmann::ordered_json& summary,
               const std::string& note);

/// The values of `column` (the first numeric one when empty) without the missing ones, which
/// `missing` allows (MissingCells::kNaN) or refuses.
Eigen::VectorXd ReadValues(const CsvTable& table, const std::string& column, MissingCells missing);

/// The pairs of values of columns `x` and `y`, without the rows where either is missing (which
/// `missing` allows, MissingCells::kNaN, or refuses).
std::pair<Eigen::VectorXd, Eigen::VectorXd> ReadValuePairs(const CsvTable& table,
                                                           const std::string& x,
                                                           const std::string& y,
                                                           MissingCells missing);

/// "a,b" as two column names; nullopt for one name; InputError naming `flag` for more or empty
/// names.
std::optional<std::pair<std::string, std::string>> TwoColumns(const std::string& columns,
                                                              const std::string& flag);

/// The flags a 2-D estimate takes from the 1-D ones: the default bandwidth rule (the normal
/// reference rule, which in 2-D is Scott's, per axis) and a number of points per axis, not auto.
/// InputError naming the flag otherwise.
void CheckTwoColumnFlags(const monitor::BandwidthSpec& bandwidth,
                         const std::optional<long>& grid_size);

/// "HX,HY": two positive finite bandwidths, as --bandwidths takes them; InputError otherwise.
monitor::Bandwidth2D ParseBandwidthPair(const std::string& text);

/// "LO:HI" with LO < HI, as --range takes it; InputError otherwise.
std::pair<double, double> ParseRange(const std::string& text);

/// Each writes its result and returns 0; bad input throws InputError.
int RunDensityCommand(const DensityCommandArgs& args);
int RunDistanceCommand(const DistanceCommandArgs& args);
int RunCusumCommand(const CusumCommandArgs& args);
int RunMonitorCommand(const MonitorCommandArgs& args);

}  // namespace repmon::experiments
