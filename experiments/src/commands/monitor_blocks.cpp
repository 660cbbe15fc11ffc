// `repmon monitor` through a log a block of rows at a time. Each stream keeps what the method
// needs (its commissioning executions until its design is done, then its state: reference, last
// estimate, drift, threshold, CUSUM) and the execution its rows are in; an execution is
// monitored once a row of another one of its stream shows it has ended. Monitoring a log in
// blocks is monitoring it online in pieces, which gives the rows of monitoring it whole.

#include "monitor_blocks.hpp"

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "monitor_detail.hpp"
#include "monitor_log.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/label_set.hpp"
#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/row_filter.hpp"
#include "repmon/experiments/table_blocks.hpp"

namespace repmon::experiments {
namespace {

using namespace monitor_detail;

/// The execution a stream's rows are in: it may go on in the next block.
struct OpenExecution {
  std::string label;
  std::string task;  ///< its --task-column cell, or empty
  std::vector<double> samples;
  std::vector<std::string> kept;  ///< its --keep cells, from its first row
};

/// Where a stream's commissioning ends: each task is commissioned from its own first executions
/// (a degenerate one not counted). With a task column they may lie anywhere in the log, so a
/// first pass finds, per stream, how many executions the first call must hold for every task's
/// to be in it; without one the count says it as the log goes by.
struct CommissioningCount {
  long position = 0;                           ///< executions of the stream so far
  std::map<std::string, long> nominal;         ///< per task: its nominal executions so far
  std::map<std::string, long> complete_after;  ///< per task: executions when it had them all
};

/// One stream's monitor as the log goes by.
struct BlockStream {
  std::optional<LeadColumn> lead;             ///< in a fleet, its name
  std::optional<monitor::OnlineState> state;  ///< once commissioned, or as --state left it
  bool continued = false;                     ///< went on from a state
  // Executions that have ended and wait to be monitored.
  std::vector<Eigen::VectorXd> ready;
  std::vector<std::string> ready_labels;
  std::vector<std::vector<std::string>> ready_kept;
  std::vector<std::string> ready_tasks;  ///< with a task column
  std::optional<OpenExecution> open;
  /// Its executions counted towards its commissioning until it is commissioned: with a task
  /// column the first pass reports them; without one they say when those waiting hold it.
  CommissioningCount count;
  /// With a task column: the executions the first call must hold (from the first pass), or
  /// none when some task lacks its nominal ones (the call at the end then says which).
  std::optional<std::size_t> commission_after;
  bool only_counting = false;  ///< the first pass
  LabelSet seen;               ///< every execution's label, for the contiguity check
  // Totals over the log.
  std::size_t rows = 0, executions = 0;
  long missing = 0, monitored = 0, alarms = 0, outside = 0;
  nlohmann::ordered_json first_alarm = nullptr, left_out = nlohmann::ordered_json::array();
  /// Of its first call, what its summary, note and warnings report: the tasks (grids, drifts;
  /// their executions counted over every call), the threshold and its design.
  std::optional<monitor::PipelineResult> first;
  CsvDelimiter delimiter = CsvDelimiter::kComma;  ///< of the log, for its summary
  // Its output: rows made so far (those not written to the file yet).
  std::string table;
  std::optional<StreamOutput> short_stream;  ///< left out (--on-short-stream skip)
};

/// Ends the open execution: it waits to be monitored.
void CloseExecution(BlockStream& s, const MonitorCommandArgs& args) {
  if (!s.open) return;
  const Eigen::Map<const Eigen::VectorXd> samples(
      s.open->samples.data(), static_cast<Eigen::Index>(s.open->samples.size()));
  ++s.executions;
  if (!s.state) {  // a nominal execution of its task, or not
    CommissioningCount& count = s.count;
    if (++count.position > args.skip && monitor::WhyNoDensity(samples).empty() &&
        ++count.nominal[s.open->task] == args.nominal) {
      count.complete_after[s.open->task] = count.position;
    }
  }
  if (s.only_counting) {
    s.open.reset();
    return;
  }
  s.ready.emplace_back(samples);
  s.ready_labels.push_back(std::move(s.open->label));
  s.ready_kept.push_back(std::move(s.open->kept));
  if (!args.task_column.empty()) s.ready_tasks.push_back(std::move(s.open->task));
  s.open.reset();
}

/// Execution j's task in `log`, or "" without a task column.
std::string TaskOf(const MonitoredLog& log, std::size_t j) {
  return log.tasks.empty() ? std::string() : log.tasks[j];
}

/// A stream's rows of one block, read as a log: the first execution may go on from the open
/// one; any other must be new to the stream.
void Absorb(BlockStream& s, const CsvTable& piece, const MonitorCommandArgs& args,
            const std::optional<monitor::SechTanhWeighting>& weighting) {
  std::optional<ContinuedExecution> continued;
  if (s.open) continued = ContinuedExecution{s.open->label, s.open->task};
  const MonitoredLog log =
      ReadMonitoredLog(piece, args, weighting, continued ? &*continued : nullptr);
  std::vector<std::vector<std::string>> kept = KeptCells(piece, args.keep, log.first_rows, 0);
  s.rows += piece.RowCount();
  s.missing += log.missing_values;
  const ExecutionRows& executions = log.executions;
  for (std::size_t j = 0; j < executions.labels.size(); ++j) {
    const auto samples = log.data.segment(executions.first_row[j], executions.row_count[j]);
    if (j > 0 || !s.open || s.open->label != executions.labels[j]) {
      CloseExecution(s, args);
      if (!s.seen.Insert(executions.labels[j])) {
        throw ExecutionAppearsAgain(executions.labels[j], piece.PlaceOf(log.first_rows[j]));
      }
      s.open = OpenExecution{executions.labels[j], TaskOf(log, j), {}, std::move(kept[j])};
    }  // (one that goes on has its task checked by ReadMonitoredLog)
    s.open->samples.insert(s.open->samples.end(), samples.begin(), samples.end());
  }
}

/// Whether the executions waiting hold a commissioning: the skipped ones, then `nominal` that
/// have a density (a degenerate one left out does not count); with tasks, every task's (as the
/// first pass found).
bool HoldsCommissioning(const BlockStream& s, const MonitorCommandArgs& args) {
  if (!args.task_column.empty()) return s.commission_after && s.ready.size() >= *s.commission_after;
  return !s.count.complete_after.empty();  // the one task's (all it counted are waiting)
}

/// Adds `r`, the figures of the executions `labels`, to the stream's totals.
void Count(BlockStream& s, CsvDelimiter delimiter, const std::vector<std::string>& labels,
           const monitor::PipelineResult& r) {
  if (!s.first) {
    s.first.emplace();
    s.first->tasks = r.tasks;
    for (monitor::TaskFigures& task : s.first->tasks) task.executions = 0;
    s.first->threshold = r.threshold;
    s.first->design = r.design;
    s.delimiter = delimiter;
  }
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {  // every call lists the state's tasks
    s.first->tasks[t].executions += r.tasks[t].executions;
  }
  s.monitored += static_cast<long>(r.monitored.size());
  s.alarms += r.cusum.alarm_count;
  if (s.first_alarm.is_null() && r.cusum.first_alarm) {
    s.first_alarm =
        labels[r.monitored[r.increment_end[static_cast<std::size_t>(*r.cusum.first_alarm)]]];
  }
  for (const auto& [position, why] : r.left_out) {
    s.left_out.push_back({{"execution", labels[position]}, {"why", why}});
  }
  s.outside += r.samples_outside_grid;
}

/// Monitors the executions waiting, once the stream is commissioned (or, at the end, says why it
/// cannot be): their rows are appended to s.table.
void Advance(BlockStream& s, const MonitorCommandArgs& args, CsvDelimiter delimiter, bool at_end) {
  monitor::PipelineOptions options = PipelineOptionsOf(args);
  options.simulation.control.stop = &InterruptFlag();  // a threshold design stops on a signal
  monitor::PipelineResult r;
  long skip = 0;
  if (!s.state) {
    if (!at_end && !HoldsCommissioning(s, args)) return;
    if (const std::string why = WhyTooShort(args, s.executions); !why.empty()) {
      if (!s.lead || args.on_short_stream != ShortStreamPolicy::kSkip) {
        CheckEnoughExecutions(args, s.executions);
      }
      s.short_stream = ShortStreamLeftOut(args, s.lead->value, s.executions, why);
      return;
    }
    s.state.emplace();
    r = monitor::StartOnlineMonitoring(s.ready, options, s.ready_labels, s.ready_tasks, *s.state);
    skip = args.skip;
  } else {
    if (s.ready.empty() && (!at_end || s.first)) return;
    r = monitor::ContinueOnlineMonitoring(s.ready, options, s.ready_labels, s.ready_tasks,
                                          *s.state);
  }
  const std::vector<std::string> labels(s.ready_labels.begin() + skip, s.ready_labels.end());
  const std::vector<std::vector<std::string>> kept(s.ready_kept.begin() + skip, s.ready_kept.end());
  const bool with_notes = args.on_degenerate == monitor::DegeneratePolicy::kSkip;
  const std::string text = MonitorTable(labels, r, args.keep, kept, with_notes, s.lead);
  s.table.append(text, MonitorHeader(args.keep, with_notes, s.lead).size(), std::string::npos);
  Count(s, delimiter, labels, r);
  s.ready.clear();
  s.ready_labels.clear();
  s.ready_kept.clear();
  s.ready_tasks.clear();
}

/// The stream's output once the log is read: its table with the header, its summary over the
/// whole log.
StreamOutput OutputOf(const BlockStream& s, const MonitorCommandArgs& args) {
  if (s.short_stream) return *s.short_stream;
  const monitor::PipelineResult& first = *s.first;
  StreamOutput out;
  const bool with_notes = args.on_degenerate == monitor::DegeneratePolicy::kSkip;
  out.table = MonitorHeader(args.keep, with_notes, s.lead) + s.table;
  out.warnings = StreamWarnings(first, s.lead, s.outside);
  out.summary = MonitorSummary(args, s.delimiter, s.rows, MonitoredLog(), {}, first);
  // The counts of every call, where MonitorSummary found those of `first` (which has none).
  out.summary["rows_with_missing_values"] = s.missing;
  out.summary["executions"] = s.executions;
  out.summary["monitored"] = s.monitored;
  out.summary["alarms"] = s.alarms;
  out.summary["first_alarm"] = s.first_alarm;
  out.summary["left_out"] = s.left_out;
  AddStateSummary(out.summary, args, args.state.empty() ? nullptr : &*s.state, s.continued,
                  s.outside);
  out.note = DriftNote(args, first) + ThresholdNote(first.threshold, args.arl, args.arl_method);
  return out;
}

/// `work(s, k)` for each stream s = streams[k] (ForEachStream).
template <typename Work>
void ForStreams(const MonitorCommandArgs& args, const std::vector<BlockStream*>& streams,
                Work&& work) {
  ForEachStream(
      args, streams.size(),
      [&](std::size_t k) { return streams[k]->lead ? &streams[k]->lead->value : nullptr; },
      [&](std::size_t k) { work(*streams[k], k); });
}

/// The streams of a log as they appear: one without --stream-column; with it, each created at
/// its first row, going on from its state when --state holds one.
class StreamsOfLog {
 public:
  /// Where each stream's commissioning ends, by its name ("" for the log's one stream): what
  /// the first pass finds with a task column.
  using CommissioningPoints = std::map<std::string, std::optional<std::size_t>>;

  /// The streams of the first pass (`points` null: they only count) or of the monitoring one.
  StreamsOfLog(const MonitorCommandArgs& args, const nlohmann::ordered_json& settings,
               const CommissioningPoints* points)
      : args_(args), points_(points) {
    const bool have_state = points && !args.state.empty() && std::filesystem::exists(args.state);
    if (args.stream_column.empty()) {
      Add({}, have_state ? std::optional(ReadMonitorState(args.state, settings)) : std::nullopt);
      return;
    }
    if (have_state) before_ = ReadFleetState(args.state, settings);
    for (const StreamState& stream : before_) previous_.emplace(stream.name, &stream.state);
  }

  /// The block's rows by stream: each stream with rows in it, and its rows.
  std::vector<BlockStream*> Split(CsvTable block, std::vector<CsvTable>& pieces) {
    pieces.clear();
    if (args_.stream_column.empty()) {
      pieces.push_back(std::move(block));
      return {streams_.front().get()};
    }
    std::vector<BlockStream*> touched;
    for (auto& [name, rows] : StreamRows(block, args_.stream_column)) {
      auto at = index_.find(name);
      if (at == index_.end()) {
        const auto previous = previous_.find(name);
        at = index_.emplace(name, streams_.size()).first;
        Add(LeadColumn{args_.stream_column, name},
            previous == previous_.end() ? std::nullopt : std::optional(*previous->second));
      }
      touched.push_back(streams_[at->second].get());
      pieces.push_back(rows.size() == block.RowCount() ? std::move(block) : block.SelectRows(rows));
    }
    return touched;
  }

  std::vector<BlockStream*> All() const {
    std::vector<BlockStream*> all;
    for (const auto& stream : streams_) all.push_back(stream.get());
    return all;
  }
  std::vector<StreamState>& Before() { return before_; }
  bool Counting() const { return points_ == nullptr; }

 private:
  void Add(std::optional<LeadColumn> lead, std::optional<monitor::OnlineState> previous) {
    auto stream = std::make_unique<BlockStream>();
    if (!points_) {
      stream->only_counting = true;
    } else if (const auto at = points_->find(lead ? lead->value : ""); at != points_->end()) {
      stream->commission_after = at->second;
    }
    stream->lead = std::move(lead);
    stream->continued = previous.has_value();
    stream->state = std::move(previous);
    streams_.push_back(std::move(stream));
  }

  const MonitorCommandArgs& args_;
  const CommissioningPoints* points_;
  std::vector<std::unique_ptr<BlockStream>> streams_;  ///< in order of first appearance
  std::map<std::string, std::size_t> index_;
  std::vector<StreamState> before_;  ///< a fleet's state as the log found it
  std::map<std::string, const monitor::OnlineState*> previous_;
};

/// Between blocks: a SIGINT or SIGTERM ends the run, leaving nothing written.
void ThrowIfInterrupted(const MonitorCommandArgs& args) {
  if (InterruptFlag().load()) throw Interrupted("interrupted", ErrorPlace::File(args.input));
}

/// How far through the log the blocks are, on stderr for a run that takes more than a few
/// seconds: in MB of the file (CSV, compressed or not) or in rows (npy).
class ReadProgressLine {
 public:
  /// `what` follows the unit: "of the log read".
  ReadProgressLine(const TableBlocks& blocks, bool quiet, const std::string& what)
      : blocks_(blocks),
        bytes_(blocks.Progress().bytes),
        line_("monitor", (bytes_ ? "MB " : "rows ") + what, Scaled(blocks.Progress().total, true),
              quiet, ProgressLine::Final::kIfBegun) {}
  void Update() { line_.Update(Scaled(blocks_.Progress().done, false)); }

 private:
  /// In MB, the total rounded up and what is done down: the line ends with the file.
  long Scaled(std::uint64_t count, bool up) const {
    if (!bytes_) return static_cast<long>(count);
    return static_cast<long>((count + (up ? 999'999 : 0)) / 1'000'000);
  }
  const TableBlocks& blocks_;
  bool bytes_;
  ProgressLine line_;
};

/// Every block of the log through its streams' monitors; a single stream's rows go to
/// `output` (when given) as they are made.
void ReadAllBlocks(const MonitorCommandArgs& args,
                   const std::optional<monitor::SechTanhWeighting>& weighting, RowSelection& where,
                   StreamsOfLog& streams, StagedFile* output) {
  const auto blocks =
      OpenTableBlocks(args.input, CsvReadOptions{ColumnsToRead(args), args.delimiter});
  const bool counting = streams.Counting();
  if (!counting) NoteDetectedDelimiter(args.input, args.delimiter, blocks->Layout().delimiter);
  const CsvDelimiter delimiter = blocks->Layout().delimiter;
  ReadProgressLine progress(
      *blocks, args.quiet,
      counting ? "of the log scanned for its tasks' commissioning" : "of the log read");
  std::size_t read = 0;
  std::vector<CsvTable> pieces;
  for (CsvTable block = blocks->Next(args.block_rows); block.RowCount() > 0;
       block = blocks->Next(args.block_rows)) {
    ThrowIfInterrupted(args);
    read += block.RowCount();
    block = where.Keep(std::move(block));
    if (block.RowCount() == 0) continue;
    ForStreams(args, streams.Split(std::move(block), pieces), [&](BlockStream& s, std::size_t k) {
      Absorb(s, pieces[k], args, weighting);
      if (!counting) Advance(s, args, delimiter, false);
    });
    if (output) {
      BlockStream& single = *streams.All().front();
      output->Append(single.table, &InterruptFlag());
      single.table.clear();
    }
    progress.Update();
  }
  if (read == 0) throw InputError(args.input + ": the file has a header but no data rows");
  where.CheckEveryValueOccurred(args.input);
  ForStreams(args, streams.All(), [&](BlockStream& s, std::size_t) {
    CloseExecution(s, args);
    if (!counting) Advance(s, args, delimiter, true);
  });
  ThrowIfInterrupted(args);
}

/// One stream's output: to its file (the rest of what ReadAllBlocks wrote) or stdout, its state,
/// its summary.
int WriteSingleStream(const MonitorCommandArgs& args, const nlohmann::ordered_json& settings,
                      BlockStream& s, std::optional<StagedFile>& output) {
  const StreamOutput out = OutputOf(s, args);
  std::cerr << out.warnings << std::flush;
  if (output) {
    output->Append(s.table);
    output->Commit();
  } else {
    WriteTextAtomically(args.output, out.table);
  }
  if (!args.state.empty()) WriteMonitorState(args.state, settings, *s.state);
  ReportRun(args.summary, out.summary, "monitor: " + out.note);
  return 0;
}

/// A fleet's outputs in the streams' order of first appearance, its state after them.
int WriteStreams(const MonitorCommandArgs& args, const nlohmann::ordered_json& settings,
                 StreamsOfLog& streams) {
  std::vector<std::string> names;
  std::vector<StreamOutput> outputs;
  std::vector<const monitor::OnlineState*> states;
  for (BlockStream* s : streams.All()) {
    names.push_back(s->lead->value);
    outputs.push_back(OutputOf(*s, args));
    states.push_back(s->short_stream ? nullptr : &*s->state);
  }
  FleetRun fleet{names, outputs, {}, nullptr, nullptr, {}};
  if (!args.state.empty()) {
    fleet.write_state = [&args, &settings,
                         after = FleetStateAfter(args, std::move(streams.Before()), names, states,
                                                 fleet.state_summary)] {
      WriteFleetState(args.state, settings, after);
    };
  }
  return WriteFleet(args, fleet);
}

/// With a task column, the first pass: per stream, the executions that hold every task's
/// nominal ones (after the skipped; a degenerate one does not count), or none when a task lacks
/// them.
StreamsOfLog::CommissioningPoints FindCommissioningPoints(
    const MonitorCommandArgs& args, const std::optional<monitor::SechTanhWeighting>& weighting,
    const nlohmann::ordered_json& settings, const std::vector<RowFilter>& filters) {
  StreamsOfLog streams(args, settings, nullptr);
  RowSelection where(filters);
  ReadAllBlocks(args, weighting, where, streams, nullptr);
  StreamsOfLog::CommissioningPoints points;
  for (const BlockStream* s : streams.All()) {
    const CommissioningCount& count = s->count;
    std::optional<std::size_t> after;
    if (!count.nominal.empty() && count.complete_after.size() == count.nominal.size()) {
      after = 0;
      for (const auto& [task, position] : count.complete_after) {
        after = std::max(*after, static_cast<std::size_t>(position));
      }
    }
    points.emplace(s->lead ? s->lead->value : "", after);
  }
  return points;
}

}  // namespace

bool MonitorsInBlocks(const MonitorCommandArgs& args) {
  return args.layout == LogLayout::kLong &&
         !TwoColumns(args.value_column, "--value-column").has_value() &&
         args.grid_policy == monitor::GridPolicy::kCommissioning &&
         args.design == StreamDesign::kPerStream;
}

int RunMonitorInBlocks(const MonitorCommandArgs& args,
                       const std::optional<monitor::SechTanhWeighting>& weighting,
                       const nlohmann::ordered_json& settings,
                       const std::vector<RowFilter>& filters) {
  const ScopedInterruptHandler interrupts;  // the staged output is removed on a signal
  StreamsOfLog::CommissioningPoints points;
  if (!args.task_column.empty())
    points = FindCommissioningPoints(args, weighting, settings, filters);
  StreamsOfLog streams(args, settings, &points);
  std::optional<StagedFile> output;
  if (args.stream_column.empty() && !args.output.empty()) {
    output.emplace(args.output);
    output->Append(MonitorHeader(args.keep, args.on_degenerate == monitor::DegeneratePolicy::kSkip,
                                 std::nullopt));
  }
  RowSelection where(filters);
  ReadAllBlocks(args, weighting, where, streams, output ? &*output : nullptr);
  if (args.stream_column.empty()) {
    return WriteSingleStream(args, settings, *streams.All().front(), output);
  }
  return WriteStreams(args, settings, streams);
}

}  // namespace repmon::experiments
