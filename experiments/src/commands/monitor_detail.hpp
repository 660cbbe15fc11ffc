#pragma once
// What `repmon monitor`'s two ways through a log share: the whole log in memory
// (monitor_command.cpp) and the log read in blocks (monitor_blocks.cpp). Its output table and
// summary, a stream's stderr lines, and a fleet's assembly. Internal to the monitor command.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "monitor_state.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/monitor/pipeline.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

struct MonitoredLog;

namespace monitor_detail {

/// A column before all others with one value on every row: the stream of a fleet's run.
struct LeadColumn {
  std::string name, value;
};

/// One stream's (or the whole log's) monitor: its table with its header line, its summary and
/// the one-line note for stderr.
struct StreamOutput {
  std::string table;
  std::string warnings;  ///< its stderr lines, said once the streams are done
  nlohmann::ordered_json summary;
  std::string note;
};

/// A fleet's outputs, made: what WriteFleet writes.
struct FleetRun {
  const std::vector<std::string>& names;
  const std::vector<StreamOutput>& outputs;
  std::string warnings;           ///< the fleet's own stderr lines (a pooled design's)
  nlohmann::ordered_json pooled;  ///< the pooled design's summary entry, or null
  nlohmann::ordered_json state_summary = nullptr;  ///< with --state
  std::function<void()> write_state;               ///< with --state, after the table
};

/// `work(k)` for k in [0, count) in parallel (--threads). Of the input errors, that of the
/// lowest k (whatever the threads' timing), placed in the log where it names no file and naming
/// its stream where `name_of(k)` (a `const std::string*`) gives one.
template <typename NameOf, typename Work>
void ForEachStream(const MonitorCommandArgs& args, std::size_t count, NameOf&& name_of,
                   Work&& work) {
  std::vector<std::optional<InputError>> errors(count);
  ParallelFor(static_cast<long>(count), args.threads, [&](long s) {
    const auto k = static_cast<std::size_t>(s);
    try {
      work(k);
    } catch (const InputError& e) {
      const InputError placed = e.In(ErrorPlace::File(args.input));
      const std::string* name = name_of(k);
      errors[k] =
          name ? InputError("stream '" + *name + "': " + placed.message(), placed.where()) : placed;
    }
  });
  for (const auto& error : errors) {
    if (error) throw *error;
  }
}

/// The output's header line, with its line break.
std::string MonitorHeader(const std::vector<std::string>& keep_names, bool with_notes,
                          const std::optional<LeadColumn>& lead);

/// The output's rows of the executions `labels` (those after the skipped ones) as `r` measured
/// them, after the header line; `kept[j]` the --keep cells of execution j.
std::string MonitorTable(const std::vector<std::string>& labels, const monitor::PipelineResult& r,
                         const std::vector<std::string>& keep_names,
                         const std::vector<std::vector<std::string>>& kept, bool with_notes,
                         const std::optional<LeadColumn>& lead);

/// The --keep columns' first value in each execution after the first `skip`.
std::vector<std::vector<std::string>> KeptCells(const CsvTable& table,
                                                const std::vector<std::string>& keep,
                                                const std::vector<std::size_t>& first_rows,
                                                long skip);

monitor::PipelineOptions PipelineOptionsOf(const MonitorCommandArgs& args);

/// The run's parameters and figures, for --summary.
nlohmann::ordered_json MonitorSummary(const MonitorCommandArgs& args, CsvDelimiter delimiter,
                                      std::size_t rows, const MonitoredLog& log,
                                      const std::vector<std::string>& labels,
                                      const monitor::PipelineResult& r);

/// The drifts, for the note on stderr.
std::string DriftNote(const MonitorCommandArgs& args, const monitor::PipelineResult& r);

/// --state: the file, whether this log went on from it, and where the monitor stands now
/// (null without a state).
void AddStateSummary(nlohmann::ordered_json& summary, const MonitorCommandArgs& args,
                     const monitor::OnlineState* state, bool continued, long samples_outside_grid);

/// The warning, when samples fell beyond the grids the nominal executions fixed.
void WarnIfOutsideTheGrids(long samples_outside, std::ostream& out);

/// Why a log (or a stream) of `executions` cannot be commissioned, or "" when it can.
std::string WhyTooShort(const MonitorCommandArgs& args, std::size_t executions);
/// InputError with WhyTooShort's reason, if any.
void CheckEnoughExecutions(const MonitorCommandArgs& args, std::size_t executions);

/// A stream too short to commission, left out (--on-short-stream skip): no rows, a note.
StreamOutput ShortStreamLeftOut(const MonitorCommandArgs& args, const std::string& stream,
                                std::size_t executions, const std::string& why);

/// The stderr lines about one stream's run (its commissioning in `result`; `samples_outside_grid`
/// over the whole run), each naming the stream in a fleet.
std::string StreamWarnings(const monitor::PipelineResult& result,
                           const std::optional<LeadColumn>& stream, long samples_outside_grid);

/// The rows of each stream (--stream-column), the streams in order of first appearance; an
/// empty cell is an InputError naming its row.
std::vector<std::pair<std::string, std::vector<std::size_t>>> StreamRows(const CsvTable& table,
                                                                         const std::string& column);

/// The fleet's table, state, summary and stderr lines, in the streams' order.
int WriteFleet(const MonitorCommandArgs& args, const FleetRun& fleet);

/// A fleet's state after this log (`after[s]`: stream s's, null when left out); `summary` gets
/// the file, the streams' count and the new and absent ones.
std::vector<StreamState> FleetStateAfter(const MonitorCommandArgs& args,
                                         std::vector<StreamState> before,
                                         const std::vector<std::string>& names,
                                         const std::vector<const monitor::OnlineState*>& after,
                                         nlohmann::ordered_json& summary);

}  // namespace monitor_detail
}  // namespace repmon::experiments
