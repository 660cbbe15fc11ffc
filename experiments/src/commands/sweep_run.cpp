#include "sweep_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "mpi_cases.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/case_journal.hpp"
#include "repmon/experiments/case_record.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/output_dir.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/progress.hpp"
#include "repmon/experiments/study.hpp"
#include "repmon/experiments/sweep.hpp"

#ifndef REPMON_VERSION_STRING
#define REPMON_VERSION_STRING "unknown"
#endif

namespace repmon::experiments {
namespace {

using Clock = std::chrono::steady_clock;
using Records = std::vector<std::optional<CaseRecord>>;

// Appends ",cell". (GCC 12 warns falsely, -Wrestrict, on `text += "," + cell`.)
void AppendCell(std::string& text, const std::string& cell) {
  text += ',';
  text += cell;
}

/// What every case shares: where tasks are found, the plan, threads per case.
struct SweepContext {
  const SweepPlan* plan = nullptr;
  std::filesystem::path config_dir;
  std::string study;
  int case_threads = 1;
  double memory_limit_bytes = kDefaultStudyMemoryBytes;
  bool quiet = false;  ///< no progress lines (`--quiet`)
};

/// Case k's typed config; errors name the case. Parsing is all the checking a case needs.
StudyConfig ParseCase(const SweepContext& context, long k) {
  try {
    return ParseStudyConfig(context.plan->ConfigOf(k), context.plan->source, context.config_dir);
  } catch (const InputError& e) {
    throw InputError(e.message() + " (in sweep case " + std::to_string(k) + ": " +
                         context.plan->Describe(k) + ")",
                     e.where());
  }
}

std::string CaseFolderName(long k, long count) {
  std::ostringstream name;
  name << std::setw(static_cast<int>(std::to_string(std::max(count - 1, 0L)).size()))
       << std::setfill('0') << k;
  return name.str();
}

/// Runs case k with its outputs in `folder` (created here, and removed again when the case fails
/// or `keep` is false). Interrupted passes through.
CaseRecord RunCase(const SweepContext& context, long k, const std::filesystem::path& folder,
                   bool keep) {
  const auto start = Clock::now();
  std::atomic<long> executions{0};
  CaseRecord record;
  record.case_index = k;
  record.seed = context.plan->SeedOf(k);
  std::error_code ignored;
  try {
    std::filesystem::remove_all(folder, ignored);
    std::filesystem::create_directories(folder);
    const StudyConfig config = ParseCase(context, k);
    StudyEnvironment env;
    env.threads = context.case_threads;
    env.memory_limit_bytes = context.memory_limit_bytes;
    env.name = context.study;
    env.quiet = true;
    env.stop = &InterruptFlag();
    env.out = folder;
    env.executions = &executions;
    const StudyOutcome outcome = RunStudy(config, env);
    WriteTextAtomically(folder / "config.resolved.json", ResolvedConfig(config).dump(2) + "\n");
    WriteTextAtomically(folder / "summary.json", outcome.summary.dump(2) + "\n");
    record.figures = outcome.figures;
  } catch (const Interrupted&) {
    std::filesystem::remove_all(folder, ignored);
    throw;
  } catch (const IoError&) {
    // A full disk or a lost folder is no fault of the case: stop the sweep, which stays
    // resumable with the cases journalled so far.
    std::filesystem::remove_all(folder, ignored);
    throw;
  } catch (const std::exception& e) {
    record.status = CaseStatus::kFailed;
    const std::string what = e.what();
    record.message = what.substr(0, what.find('\n'));
  }
  if (!keep || !record.ok()) std::filesystem::remove_all(folder, ignored);
  record.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  record.executions = executions.load();
  return record;
}

/// Runs case k in `case_root`/.k and, when it succeeded and its outputs are kept, renames the
/// folder to `case_root`/k before returning the record: the folder comes first, so that a
/// recorded case always has its folder. Nothing when interrupted.
std::optional<CaseRecord> RunAndFileCase(const SweepContext& context, long k,
                                         const std::filesystem::path& case_root) {
  const long count = context.plan->CaseCount();
  const auto final_folder = case_root / CaseFolderName(k, count);
  const auto work_folder = case_root / std::string(".").append(CaseFolderName(k, count));
  const bool keep = context.plan->keep_case_outputs;
  std::optional<CaseRecord> record;
  try {
    record = RunCase(context, k, work_folder, keep);
  } catch (const Interrupted&) {
    return std::nullopt;
  }
  if (keep && record->ok()) std::filesystem::rename(work_folder, final_folder);
  return record;
}

std::string Payload(const CaseRecord& record) {
  return nlohmann::ordered_json(record).dump();
}

CaseRecord RecordOf(const std::string& payload) {
  return nlohmann::ordered_json::parse(payload).get<CaseRecord>();
}

/// The leading columns of cases.csv and --list-cases: case, the swept values, and the case's
/// seed, unless "/seed" is itself swept (its column then holds the seed).
std::string CaseColumnsHeader(const SweepPlan& plan) {
  std::string text = "case";
  for (const auto& p : plan.parameters) AppendCell(text, CsvCell(SweepColumnName(p.path)));
  if (plan.SweptSeedIndex() < 0) text += ",seed";
  return text;
}

std::string CaseColumns(const SweepPlan& plan, long k) {
  std::string text = std::to_string(k);
  for (const auto& v : plan.ValuesOf(k)) AppendCell(text, CsvCell(v));
  if (plan.SweptSeedIndex() < 0) AppendCell(text, std::to_string(plan.SeedOf(k)));
  return text;
}

/// cases.csv: the case columns above, status, the key figures (the union over all cases, in
/// order of first appearance), message.
void WriteCasesTable(const std::filesystem::path& path, const SweepPlan& plan,
                     const Records& records) {
  std::vector<std::string> names;
  std::map<std::string, bool> known;
  for (const auto& r : records) {
    for (const KeyFigure& f : r->figures) {
      if (!known[f.name]) names.push_back(f.name);
      known[f.name] = true;
    }
  }
  std::string text = CaseColumnsHeader(plan) + ",status";
  for (const auto& name : names) AppendCell(text, CsvCell(name));
  text += ",message\n";
  for (const auto& r : records) {
    text += CaseColumns(plan, r->case_index);
    AppendCell(text, r->ok() ? "ok" : "failed");
    for (const auto& name : names) {
      text += ",";
      for (const KeyFigure& f : r->figures) {
        if (f.name == name) text += std::isfinite(f.value) ? FormatNumber(f.value) : "nan";
      }
    }
    AppendCell(text, CsvCell(r->message));
    text += '\n';
  }
  WriteTextAtomically(path, text);
}

void WriteTimingsTable(const std::filesystem::path& path, const Records& records) {
  std::string text = "case,seconds,executions\n";
  for (const auto& r : records) {
    text += std::to_string(r->case_index) + "," + FormatNumber(r->seconds) + "," +
            std::to_string(r->executions) + "\n";
  }
  WriteTextAtomically(path, text);
}

nlohmann::ordered_json SweepSummary(const SweepPlan& plan, const std::string& study,
                                    const Records& records) {
  nlohmann::ordered_json summary;
  summary["study"] = study;
  summary["cases"] = plan.CaseCount();
  long failed = 0;
  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  for (const auto& r : records) {
    if (r->ok()) continue;
    ++failed;
    failures.push_back({{"case", r->case_index}, {"message", r->message}});
  }
  summary["succeeded"] = static_cast<long>(records.size()) - failed;
  summary["failed"] = failed;
  nlohmann::ordered_json parameters = nlohmann::ordered_json::array();
  for (const auto& p : plan.parameters) parameters.push_back(nlohmann::ordered_json(p.Resolved()));
  summary["parameters"] = parameters;
  summary["common_random_numbers"] = plan.common_random_numbers;
  summary["failures"] = failures;
  return summary;
}

/// The sweep's results folder while it runs: ".<name>.partial" beside the destination, holding
/// the plan, the journal and the finished cases' folders. It survives a crash (that is what
/// resuming reads) and is renamed into place when the last case is done. A lock keeps two runs
/// from sharing it.
class SweepFolder {
 public:
  SweepFolder(const std::filesystem::path& destination, const std::string& plan_text)
      : destination_(destination), path_(StagingPathFor(destination)) {
    if (std::filesystem::exists(destination_)) {
      throw InputError("exists already; remove it or choose another --out",
                       ErrorPlace::File(destination_.string()));
    }
    std::filesystem::create_directories(path_ / "cases");
    lock_fd_ = ::open((path_ / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      throw InputError("another repmon run is using this folder", ErrorPlace::File(path_.string()));
    }
    const auto plan_path = path_ / "plan.json";
    if (!std::filesystem::exists(plan_path)) {
      WriteTextAtomically(plan_path, plan_text);
      return;
    }
    std::ifstream in(plan_path);
    std::stringstream buffer;
    buffer << in.rdbuf();
    if (buffer.str() != plan_text) {
      throw InputError(
          "holds an unfinished run of a different config or repmon version; remove it or "
          "choose another --out",
          ErrorPlace::File(path_.string()));
    }
    resumed_ = true;
  }
  ~SweepFolder() {
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }
  SweepFolder(const SweepFolder&) = delete;
  SweepFolder& operator=(const SweepFolder&) = delete;

  static std::filesystem::path StagingPathFor(const std::filesystem::path& destination) {
    const auto parent =
        destination.has_parent_path() ? destination.parent_path() : std::filesystem::path(".");
    std::string name = ".";
    name.append(destination.filename().string()).append(".partial");
    return parent / name;
  }
  const std::filesystem::path& path() const { return path_; }
  bool resumed() const { return resumed_; }

  /// Drops the bookkeeping files (and cases/ when no case kept a folder) and renames the folder
  /// into place.
  void Commit() {
    std::filesystem::remove(path_ / "plan.json");
    std::filesystem::remove(path_ / "cases.journal");
    std::filesystem::remove(path_ / "lock");
    if (std::filesystem::is_empty(path_ / "cases")) std::filesystem::remove(path_ / "cases");
    RenameFolderNoReplace(path_, destination_);
  }

 private:
  std::filesystem::path destination_;
  std::filesystem::path path_;
  int lock_fd_ = -1;
  bool resumed_ = false;
};

class SweepProgress {
 public:
  SweepProgress(std::string study, long total, long resumed)
      : study_(std::move(study)),
        total_(total),
        done_(resumed),
        resumed_(resumed),
        terminal_(::isatty(2) != 0),
        start_(Clock::now()),
        last_(start_) {}
  void CaseDone(bool failed) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    failed_ += failed ? 1 : 0;
    const auto now = Clock::now();
    if (done_ < total_ && now - last_ < std::chrono::seconds(terminal_ ? 0 : 3)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const long run = done_ - resumed_;
    std::cerr << (terminal_ ? "\r" : "") << "run sweep " << study_ << ": " << done_ << "/" << total_
              << " cases (" << resumed_ << " resumed, " << failed_ << " failed), "
              << static_cast<long>(elapsed) << " s";
    if (run > 0 && done_ < total_) {
      std::cerr << ", about "
                << static_cast<long>(elapsed / static_cast<double>(run) *
                                     static_cast<double>(total_ - done_))
                << " s to go";
    }
    std::cerr << (terminal_ ? "   " : "\n") << std::flush;
  }
  ~SweepProgress() {
    if (terminal_) std::cerr << "\n";
  }

 private:
  std::string study_;
  long total_, done_, resumed_, failed_ = 0;
  bool terminal_;
  Clock::time_point start_, last_;
  std::mutex mutex_;
};

std::filesystem::path OutputOf(const RunCommandArgs& args, const std::string& default_name) {
  return args.out.empty() ? std::filesystem::path("results") / default_name
                          : OutputFolderPath(args.out);
}

/// `--case K`: case K alone into a study folder, with a one-row cases.csv.
int RunOneCase(const RunCommandArgs& args, const SweepContext& context,
               const std::filesystem::path& config_path) {
  const long k = *args.case_index;
  const std::filesystem::path out =
      OutputOf(args, config_path.stem().string() + "-case-" + std::to_string(k));
  StagedOutputDir staged(out);
  ScopedInterruptHandler interrupt;
  const Records records = {RunCase(context, k, staged.path(), true)};
  const CaseRecord& record = *records.front();
  std::filesystem::create_directories(staged.path());  // RunCase removes it when the case fails
  WriteCasesTable(staged / "cases.csv", *context.plan, records);
  WriteTimingsTable(staged / "timings.csv", records);
  if (args.draw_figures && record.ok()) args.draw_figures(staged.path(), FigureKind::kStudy);
  staged.Commit();
  std::cerr << "run: case " << k << " (" << context.plan->Describe(k) << ") "
            << (record.ok() ? "done" : "failed: " + record.message) << ", results in "
            << out.string() << std::endl;
  return record.ok() ? 0 : kCasesFailedExit;
}

/// `--list-cases` and `--case K`, on rank 0 alone.
int ListOrReplay(const RunCommandArgs& args, SweepContext& context,
                 const std::filesystem::path& config_path, int threads) {
  const SweepPlan& plan = *context.plan;
  const long count = plan.CaseCount();
  if (args.list_cases) {
    std::string text = CaseColumnsHeader(plan) + "\n";
    for (long k = 0; k < count; ++k) text += CaseColumns(plan, k) + "\n";
    std::cout << text << std::flush;
    return 0;
  }
  if (*args.case_index < 0 || *args.case_index >= count) {
    throw InputError("expected a case in [0, " + std::to_string(count - 1) + "], found " +
                         std::to_string(*args.case_index),
                     ErrorPlace::Parameter("--case"));
  }
  ParseCase(context, *args.case_index);
  context.case_threads = threads;
  return RunOneCase(args, context, config_path);
}

/// Checks every case before any runs, so that a bad value fails now and not hours in. Returns
/// the sweep's config.resolved.json: case 0's resolved config with the master seed and the sweep
/// section (each swept parameter as given: listed values, or a range as a range).
nlohmann::ordered_json PlanSweep(const SweepContext& context) {
  const SweepPlan& plan = *context.plan;
  nlohmann::ordered_json resolved = ResolvedConfig(ParseCase(context, 0));
  // Only a plan that takes a while says so: a line once 10 s have passed, and the last one.
  ProgressLine progress("run", "sweep cases checked", plan.CaseCount(), context.quiet,
                        ProgressLine::Final::kIfBegun);
  for (long k = 1; k < plan.CaseCount(); ++k) {
    if (InterruptFlag().load()) throw Interrupted("run: interrupted while checking the cases");
    ParseCase(context, k);
    progress.Update(k + 1);
  }
  resolved["seed"] = plan.master_seed;
  resolved["sweep"] = plan.section;
  return resolved;
}

/// The sweep's folder, journal and the cases finished by an earlier, interrupted run.
struct SweepState {
  std::unique_ptr<SweepFolder> folder;
  std::unique_ptr<CaseJournal> journal;
  Records records;
  long resumed = 0;
};

SweepState ResumeSweep(const SweepPlan& plan, const nlohmann::json& config,
                       const std::filesystem::path& out) {
  const long count = plan.CaseCount();
  SweepState state;
  const nlohmann::json plan_record = {{"repmon", REPMON_VERSION_STRING}, {"config", config}};
  state.folder = std::make_unique<SweepFolder>(out, plan_record.dump(2) + "\n");
  const std::filesystem::path journal_path = state.folder->path() / "cases.journal";
  state.journal = std::make_unique<CaseJournal>(journal_path);
  state.records.resize(static_cast<std::size_t>(count));
  for (const std::string& payload : state.journal->TakeRecords()) {
    CaseRecord r;
    try {
      r = RecordOf(payload);
    } catch (const std::exception&) {
      r.case_index = -1;
    }
    if (r.case_index < 0 || r.case_index >= count) {
      throw InputError("a record names no case of this plan",
                       ErrorPlace::File(journal_path.string()));
    }
    auto& slot = state.records[static_cast<std::size_t>(r.case_index)];
    if (!slot) ++state.resumed;
    slot = std::move(r);
  }
  // Any case folder but those of the finished cases is stale.
  for (const auto& entry : std::filesystem::directory_iterator(state.folder->path() / "cases")) {
    const std::string name = entry.path().filename().string();
    const bool finished =
        !name.empty() && name.find_first_not_of("0123456789") == std::string::npos &&
        std::stol(name) < count && state.records[static_cast<std::size_t>(std::stol(name))];
    if (!finished) std::filesystem::remove_all(entry.path());
  }
  return state;
}

/// Runs the cases not yet finished, locally and on the other MPI ranks, journalling each record
/// as it arrives. Returns the executions simulated, or nothing when a signal (here or on another
/// rank) left cases unfinished.
std::optional<long> ExecuteSweep(const mpi::Session& session, SweepContext& context,
                                 SweepState& state, int threads) {
  const long count = context.plan->CaseCount();
  std::vector<long> pending;
  for (long k = 0; k < count; ++k) {
    if (!state.records[static_cast<std::size_t>(k)]) pending.push_back(k);
  }
  // Many cases: one thread each, cases side by side. Fewer cases than threads: threads inside.
  const long pending_count = static_cast<long>(pending.size());
  const int case_parallelism = pending_count >= threads ? threads : 1;
  context.case_threads = pending_count >= threads ? 1 : threads;
  const std::filesystem::path case_root = state.folder->path() / "cases";
  std::atomic<long> executions{0};
  std::mutex records_mutex;
  SweepProgress progress(context.study, count, state.resumed);
  auto keep_record = [&](CaseRecord record) {
    state.journal->Append(Payload(record));
    executions += record.executions;
    progress.CaseDone(!record.ok());
    std::lock_guard<std::mutex> lock(records_mutex);
    state.records[static_cast<std::size_t>(record.case_index)] = std::move(record);
  };
  mpi::Coordinate(
      session, pending, case_parallelism,
      [&](long k) {
        std::optional<CaseRecord> record = RunAndFileCase(context, k, case_root);
        if (record) keep_record(std::move(*record));
      },
      [&](const std::string& payload) { keep_record(RecordOf(payload)); }, InterruptFlag());
  long finished = 0;
  for (const auto& r : state.records) finished += r ? 1 : 0;
  // Unfinished cases without a signal here: another rank was stopped (under MPI).
  if (InterruptFlag().load() || finished < count) {
    std::cerr << "run: interrupted; " << finished << " of " << count << " cases are kept in "
              << state.folder->path().string() << "; run the same command again to finish"
              << std::endl;
    return std::nullopt;
  }
  return executions.load();
}

/// Writes the sweep's tables and summary into its folder and moves it into place. Returns the
/// number of failed cases.
long ReportSweep(const RunCommandArgs& args, const SweepContext& context, SweepState& state,
                 const nlohmann::ordered_json& resolved, const nlohmann::ordered_json& timings) {
  const std::filesystem::path folder = state.folder->path();
  const nlohmann::ordered_json summary = SweepSummary(*context.plan, context.study, state.records);
  WriteCasesTable(folder / "cases.csv", *context.plan, state.records);
  WriteTimingsTable(folder / "timings.csv", state.records);
  WriteTextAtomically(folder / "config.resolved.json", resolved.dump(2) + "\n");
  WriteTextAtomically(folder / "summary.json", summary.dump(2) + "\n");
  WriteTextAtomically(folder / "timings.json", timings.dump(2) + "\n");
  if (args.draw_figures) args.draw_figures(folder, FigureKind::kSweep);
  state.folder->Commit();
  return summary["failed"].get<long>();
}

/// Ranks other than 0 under MPI: set-up (checks, folder, journal) is rank 0's, and so is the
/// verdict: rank 0 reports bad input and interruptions and sets the exit code. These ranks end
/// quietly with 0, since mpirun kills the job at the first rank to exit non-zero, which could
/// cut rank 0 short before it has written its message.
int ServeSweep(const mpi::Session& session, SweepContext& context, const std::filesystem::path& out,
               int threads) {
  if (!mpi::BroadcastReady(session, false)) return 0;
  context.case_threads = threads;
  const std::filesystem::path case_root = SweepFolder::StagingPathFor(out) / "cases";
  mpi::Serve(session, [&](long k) -> std::optional<std::string> {
    const std::optional<CaseRecord> record = RunAndFileCase(context, k, case_root);
    if (!record) return std::nullopt;
    return Payload(*record);
  });
  return 0;
}

}  // namespace

int RunSweepCommand(const RunCommandArgs& args, const nlohmann::json& config,
                    const std::filesystem::path& config_path) {
  const mpi::Session session;
  std::optional<SweepPlan> parsed;
  try {
    parsed.emplace(ParseSweepPlan(config, config_path.string()));
  } catch (const InputError&) {
    if (session.rank() != 0) return 0;  // every rank reads the same file; rank 0 reports
    throw;
  }
  // The study's name, for progress lines (case 0's parse checks it properly).
  const auto study = config.find("study");
  const std::string name =
      study != config.end() && study->is_string() ? study->get<std::string>() : "";
  SweepContext context{&*parsed, config_path.parent_path(), name,
                       1,        args.memory_limit_bytes,   args.quiet};
  const int threads = args.threads == 0 ? DefaultThreadCount() : args.threads;
  if (args.list_cases || args.case_index) {
    if (session.rank() != 0) return 0;  // under mpirun, rank 0 alone lists or replays
    return ListOrReplay(args, context, config_path, threads);
  }
  const std::filesystem::path out = OutputOf(args, config_path.stem().string());
  ScopedInterruptHandler interrupt;
  if (session.rank() != 0) return ServeSweep(session, context, out, threads);

  SweepState state;
  nlohmann::ordered_json resolved;
  try {
    resolved = PlanSweep(context);
    state = ResumeSweep(*context.plan, config, out);
  } catch (...) {
    mpi::BroadcastReady(session, false);
    throw;
  }
  mpi::BroadcastReady(session, true);
  if (state.journal->discarded_bytes() > 0) {
    std::cerr << "run: cut off a torn last record of " << state.journal->discarded_bytes()
              << " bytes in the journal; that case runs again" << std::endl;
  }
  const long count = context.plan->CaseCount();
  if (state.folder->resumed()) {
    std::cerr << "run: resuming " << state.folder->path().string() << ": " << state.resumed
              << " of " << count << " cases finished before" << std::endl;
  }
  const auto start = Clock::now();
  const std::optional<long> executions = ExecuteSweep(session, context, state, threads);
  if (!executions) return 128 + (InterruptSignal() == 0 ? SIGTERM : InterruptSignal());
  state.journal.reset();
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const long run_now = count - state.resumed;
  const nlohmann::ordered_json timings = {{"seconds", seconds},
                                          {"threads", threads},
                                          {"ranks", session.size()},
                                          {"cases_run", run_now},
                                          {"cases_resumed", state.resumed},
                                          {"executions", *executions}};
  const long failed = ReportSweep(args, context, state, resolved, timings);
  std::cerr << "run sweep " << context.study << ": " << count << " cases (" << state.resumed
            << " resumed, " << run_now << " run now, " << failed << " failed), " << *executions
            << " executions simulated in " << static_cast<long>(seconds) << " s; results in "
            << out.string() << std::endl;
  return failed > 0 ? kCasesFailedExit : 0;
}

}  // namespace repmon::experiments
