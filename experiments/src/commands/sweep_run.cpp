#include "sweep_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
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

#include "../studies/studies.hpp"
#include "mpi_cases.hpp"
#include "repmon/experiments/case_journal.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/errors.hpp"
#include "repmon/experiments/interrupt.hpp"
#include "repmon/experiments/output_dir.hpp"
#include "repmon/experiments/parallel.hpp"
#include "repmon/experiments/sweep.hpp"

#ifndef REPMON_VERSION_STRING
#define REPMON_VERSION_STRING "unknown"
#endif

namespace repmon::experiments {
namespace {

using Clock = std::chrono::steady_clock;

std::string FirstLineOf(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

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
};

studies::StudyEnvironment CaseEnvironment(const SweepContext& context) {
  studies::StudyEnvironment env;
  env.config_dir = context.config_dir;
  env.threads = context.case_threads;
  env.name = context.study;
  env.quiet = true;
  env.stop = &InterruptFlag();
  return env;
}

/// Reads case k's config as the study would, without running it; errors name the case. With
/// `resolved`, the values read (defaults filled in) are recorded there.
void ValidateCase(const SweepContext& context, long k, nlohmann::ordered_json* resolved = nullptr) {
  const nlohmann::json config_json = context.plan->ConfigOf(k);
  JsonObject config(config_json, context.plan->source, "", resolved);
  studies::StudyEnvironment env = CaseEnvironment(context);
  env.validate_only = true;
  try {
    studies::RunStudy(config, env);
  } catch (const InputError& e) {
    throw InputError(FirstLineOf(e.what()) + " (in sweep case " + std::to_string(k) + ": " +
                     context.plan->Describe(k) + ")");
  }
}

std::string CaseFolderName(long k, long count) {
  std::ostringstream name;
  name << std::setw(static_cast<int>(std::to_string(std::max(count - 1, 0L)).size()))
       << std::setfill('0') << k;
  return name.str();
}

/// Runs case k with its outputs in `folder` (created here, and removed again when the case fails
/// or `keep` is false). Returns the case's record; Interrupted passes through.
nlohmann::ordered_json RunCase(const SweepContext& context, long k,
                               const std::filesystem::path& folder, bool keep) {
  const auto start = Clock::now();
  std::atomic<long> executions{0};
  nlohmann::ordered_json record;
  record["case"] = k;
  record["seed"] = context.plan->SeedOf(k);
  std::error_code ignored;
  try {
    std::filesystem::remove_all(folder, ignored);
    std::filesystem::create_directories(folder);
    const nlohmann::json config_json = context.plan->ConfigOf(k);
    nlohmann::ordered_json resolved;
    JsonObject config(config_json, context.plan->source, "", &resolved);
    studies::StudyEnvironment env = CaseEnvironment(context);
    env.out = folder;
    env.executions = &executions;
    const nlohmann::ordered_json summary = studies::RunStudy(config, env);
    WriteTextAtomically(folder / "config.resolved.json", resolved.dump(2) + "\n");
    WriteTextAtomically(folder / "summary.json", summary.dump(2) + "\n");
    record["status"] = "ok";
    record["message"] = "";
    record["figures"] = studies::KeyFigures(summary);
  } catch (const Interrupted&) {
    std::filesystem::remove_all(folder, ignored);
    throw;
  } catch (const std::exception& e) {
    record["status"] = "failed";
    record["message"] = FirstLineOf(e.what());
    record["figures"] = nlohmann::ordered_json::object();
  }
  if (!keep || record["status"] != "ok") std::filesystem::remove_all(folder, ignored);
  record["seconds"] = std::chrono::duration<double>(Clock::now() - start).count();
  record["executions"] = executions.load();
  return record;
}

/// Runs case k of a sweep in `case_root`/.k and, when it succeeded and its outputs are kept,
/// renames the folder to `case_root`/k before returning the record (as a journal payload): the
/// folder comes first, so that a recorded case always has its folder. Nothing when interrupted.
std::optional<std::string> RunAndFileCase(const SweepContext& context, long k,
                                          const std::filesystem::path& case_root) {
  const long count = context.plan->CaseCount();
  const auto final_folder = case_root / CaseFolderName(k, count);
  const auto work_folder = case_root / std::string(".").append(CaseFolderName(k, count));
  const bool keep = context.plan->keep_case_outputs;
  nlohmann::ordered_json record;
  try {
    record = RunCase(context, k, work_folder, keep);
  } catch (const Interrupted&) {
    return std::nullopt;
  }
  if (keep && record["status"] == "ok") std::filesystem::rename(work_folder, final_folder);
  return record.dump();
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

/// cases.csv: the case columns above, status, the key figures (the union over all cases,
/// in order of first appearance), message. `records` are the cases' journal payloads, sorted by
/// case; they are parsed one at a time (twice), so that memory stays at one line per case.
void WriteCasesTable(const std::filesystem::path& path, const SweepPlan& plan,
                     const std::vector<std::string>& records) {
  std::vector<std::string> figure_names;
  std::map<std::string, bool> known;
  for (const auto& line : records) {
    const auto r = nlohmann::ordered_json::parse(line);
    for (const auto& [name, value] : r.at("figures").items()) {
      if (!known[name]) figure_names.push_back(name);
      known[name] = true;
    }
  }
  std::string text = CaseColumnsHeader(plan) + ",status";
  for (const auto& name : figure_names) AppendCell(text, CsvCell(name));
  text += ",message\n";
  for (const auto& line : records) {
    const auto r = nlohmann::ordered_json::parse(line);
    text += CaseColumns(plan, r["case"].get<long>());
    AppendCell(text, r["status"].get<std::string>());
    for (const auto& name : figure_names) {
      text += ",";
      const auto& figures = r["figures"];
      if (!figures.contains(name)) continue;
      text += figures[name].is_number() ? FormatNumber(figures[name].get<double>()) : "nan";
    }
    AppendCell(text, CsvCell(r["message"]));
    text += '\n';
  }
  WriteTextAtomically(path, text);
}

void WriteTimingsTable(const std::filesystem::path& path, const std::vector<std::string>& records) {
  std::string text = "case,seconds,executions\n";
  for (const auto& line : records) {
    const auto r = nlohmann::ordered_json::parse(line);
    text += std::to_string(r["case"].get<long>()) + "," + FormatNumber(r["seconds"].get<double>()) +
            "," + std::to_string(r["executions"].get<long>()) + "\n";
  }
  WriteTextAtomically(path, text);
}

/// The sweep's results folder while it runs: ".<name>.partial" beside the destination, holding
/// the plan, the journal and the finished cases' folders. It survives a crash (that is what
/// resuming reads) and is renamed into place when the last case is done. A lock keeps two runs
/// from sharing it.
class SweepFolder {
 public:
  SweepFolder(const std::filesystem::path& destination, const std::string& plan_text)
      : destination_(destination) {
    if (std::filesystem::exists(destination_)) {
      throw InputError(destination_.string() +
                       ": exists already; remove it or choose another --out");
    }
    path_ = StagingPathFor(destination_);
    std::filesystem::create_directories(path_ / "cases");
    lock_fd_ = ::open((path_ / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
      throw InputError(path_.string() + ": another repmon run is using this folder");
    }
    const auto plan_path = path_ / "plan.json";
    if (std::filesystem::exists(plan_path)) {
      std::ifstream in(plan_path);
      std::stringstream buffer;
      buffer << in.rdbuf();
      if (buffer.str() != plan_text) {
        throw InputError(path_.string() +
                         ": holds an unfinished run of a different config or "
                         "repmon version; remove it or choose another --out");
      }
      resumed_ = true;
    } else {
      WriteTextAtomically(plan_path, plan_text);
    }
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
    std::filesystem::rename(path_, destination_);
  }

 private:
  std::filesystem::path destination_;
  std::filesystem::path path_;
  int lock_fd_ = -1;
  bool resumed_ = false;
};

nlohmann::ordered_json SweepSummary(const SweepPlan& plan, const std::string& study,
                                    const std::vector<std::string>& records) {
  nlohmann::ordered_json summary;
  summary["study"] = study;
  summary["cases"] = plan.CaseCount();
  long failed = 0;
  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  for (const auto& line : records) {
    const auto r = nlohmann::ordered_json::parse(line);
    if (r["status"] == "ok") continue;
    ++failed;
    failures.push_back({{"case", r["case"]}, {"message", r["message"]}});
  }
  summary["succeeded"] = static_cast<long>(records.size()) - failed;
  summary["failed"] = failed;
  nlohmann::ordered_json parameters = nlohmann::ordered_json::array();
  for (const auto& p : plan.parameters)
    parameters.push_back({{"path", p.path}, {"values", p.values}});
  summary["parameters"] = parameters;
  summary["common_random_numbers"] = plan.common_random_numbers;
  summary["failures"] = failures;
  return summary;
}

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

int RunOneCase(const RunCommandArgs& args, const SweepContext& context,
               const std::filesystem::path& config_path) {
  const long k = args.case_index;
  const std::filesystem::path out =
      args.out.empty() ? std::filesystem::path("results") /
                             (config_path.stem().string() + "-case-" + std::to_string(k))
                       : std::filesystem::path(args.out);
  StagedOutputDir staged(out);
  ScopedInterruptHandler interrupt;
  const nlohmann::ordered_json record = RunCase(context, k, staged.path(), true);
  const std::vector<std::string> records = {record.dump()};
  std::filesystem::create_directories(staged.path());  // RunCase removes it when the case fails
  WriteCasesTable(staged / "cases.csv", *context.plan, records);
  WriteTimingsTable(staged / "timings.csv", records);
  if (args.figures && record["status"] == "ok") MakeFigures(staged.path(), "plot_study.py");
  staged.Commit();
  const bool ok = record["status"] == "ok";
  std::cerr << "run: case " << k << " (" << context.plan->Describe(k) << ") "
            << (ok ? "done" : "failed: " + record["message"].get<std::string>()) << ", results in "
            << out.string() << std::endl;
  return ok ? 0 : kCasesFailedExit;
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
  const SweepPlan& plan = *parsed;
  const long count = plan.CaseCount();
  SweepContext context;
  context.plan = &plan;
  context.config_dir = config_path.parent_path();
  context.study = config.value("study", "");
  const int threads = args.threads == 0 ? DefaultThreadCount() : args.threads;

  if (args.list_cases || args.case_index >= 0) {
    if (session.rank() != 0) return 0;  // under mpirun, rank 0 alone lists or replays
    if (args.list_cases) {
      std::string text = CaseColumnsHeader(plan) + "\n";
      for (long k = 0; k < count; ++k) text += CaseColumns(plan, k) + "\n";
      std::cout << text << std::flush;
      return 0;
    }
    if (args.case_index >= count) {
      throw InputError("--case: expected a case in [0, " + std::to_string(count - 1) + "], found " +
                       std::to_string(args.case_index));
    }
    ValidateCase(context, args.case_index);
    context.case_threads = threads;
    return RunOneCase(args, context, config_path);
  }

  const std::filesystem::path out = args.out.empty()
                                        ? std::filesystem::path("results") / config_path.stem()
                                        : std::filesystem::path(args.out);
  const std::filesystem::path case_root = SweepFolder::StagingPathFor(out) / "cases";
  ScopedInterruptHandler interrupt;
  if (session.rank() != 0) {
    // Set-up (checks, folder, journal) is rank 0's, and so is the verdict: rank 0 reports bad
    // input and interruptions and sets the exit code. These ranks end quietly with 0, since
    // mpirun kills the job at the first rank to exit non-zero, which could cut rank 0 short
    // before it has written its message.
    if (!mpi::BroadcastReady(session, false)) return 0;
    context.case_threads = threads;
    mpi::Serve(session, [&](long k) { return RunAndFileCase(context, k, case_root); });
    return 0;
  }

  std::unique_ptr<SweepFolder> folder;
  std::unique_ptr<CaseJournal> journal;
  nlohmann::ordered_json resolved_config;
  std::vector<std::string> lines(static_cast<std::size_t>(count));
  std::vector<long> pending;
  long resumed = 0;
  try {
    // Every case is checked before any runs, so a bad value fails now and not hours in.
    // Case 0's resolved config, with the master seed and the sweep section (which lists every
    // swept value), is the sweep's config.resolved.json.
    ValidateCase(context, 0, &resolved_config);
    for (long k = 1; k < count; ++k) ValidateCase(context, k);
    resolved_config["seed"] = plan.master_seed;
    resolved_config["sweep"] = plan.section;
    const nlohmann::json plan_record = {{"repmon", REPMON_VERSION_STRING}, {"config", config}};
    folder = std::make_unique<SweepFolder>(out, plan_record.dump(2) + "\n");
    journal = std::make_unique<CaseJournal>(folder->path() / "cases.journal");
    // Finished cases from an earlier, interrupted run; any other case folder is stale.
    for (const std::string& payload : journal->TakeRecords()) {
      const nlohmann::ordered_json r = nlohmann::ordered_json::parse(payload, nullptr, false);
      const long k = r.is_object() && r.contains("case") ? r["case"].get<long>() : -1;
      if (k < 0 || k >= count) {
        throw InputError((folder->path() / "cases.journal").string() +
                         ": a record names no case of this plan");
      }
      if (lines[static_cast<std::size_t>(k)].empty()) ++resumed;
      lines[static_cast<std::size_t>(k)] = payload;
    }
    for (const auto& entry : std::filesystem::directory_iterator(case_root)) {
      const std::string name = entry.path().filename().string();
      const bool finished =
          !name.empty() && name.find_first_not_of("0123456789") == std::string::npos &&
          std::stol(name) < count && !lines[static_cast<std::size_t>(std::stol(name))].empty();
      if (!finished) std::filesystem::remove_all(entry.path());
    }
  } catch (...) {
    mpi::BroadcastReady(session, false);
    throw;
  }
  mpi::BroadcastReady(session, true);
  if (journal->discarded_bytes() > 0) {
    std::cerr << "run: cut off a torn last record of " << journal->discarded_bytes()
              << " bytes in the journal; that case runs again" << std::endl;
  }
  for (long k = 0; k < count; ++k) {
    if (lines[static_cast<std::size_t>(k)].empty()) pending.push_back(k);
  }
  if (folder->resumed()) {
    std::cerr << "run: resuming " << folder->path().string() << ": " << resumed << " of " << count
              << " cases finished before" << std::endl;
  }

  // Many cases: one thread each, cases side by side. Fewer cases than threads: threads inside.
  const long pending_count = static_cast<long>(pending.size());
  const int case_parallelism = pending_count >= threads ? threads : 1;
  context.case_threads = pending_count >= threads ? 1 : threads;
  std::atomic<long> executions{0};
  const auto start = Clock::now();
  std::mutex lines_mutex;
  {
    SweepProgress progress(context.study, count, resumed);
    auto keep_record = [&](const std::string& payload) {
      const nlohmann::ordered_json record = nlohmann::ordered_json::parse(payload);
      journal->Append(payload);
      executions += record["executions"].get<long>();
      {
        std::lock_guard<std::mutex> lock(lines_mutex);
        lines[static_cast<std::size_t>(record["case"].get<long>())] = payload;
      }
      progress.CaseDone(record["status"] != "ok");
    };
    mpi::Coordinate(
        session, pending, case_parallelism,
        [&](long k) {
          const std::optional<std::string> record = RunAndFileCase(context, k, case_root);
          if (record) keep_record(*record);
        },
        keep_record, InterruptFlag());
    long finished = 0;
    for (const auto& line : lines) finished += line.empty() ? 0 : 1;
    // Unfinished cases without a signal here: another rank was stopped (under MPI).
    if (InterruptFlag().load() || finished < count) {
      std::cerr << "run: interrupted; " << finished << " of " << count << " cases are kept in "
                << folder->path().string() << "; run the same command again to finish" << std::endl;
      return 128 + (InterruptSignal() == 0 ? SIGTERM : InterruptSignal());
    }
  }
  journal.reset();

  const nlohmann::ordered_json summary = SweepSummary(plan, context.study, lines);
  WriteCasesTable(folder->path() / "cases.csv", plan, lines);
  WriteTimingsTable(folder->path() / "timings.csv", lines);
  WriteTextAtomically(folder->path() / "config.resolved.json", resolved_config.dump(2) + "\n");
  WriteTextAtomically(folder->path() / "summary.json", summary.dump(2) + "\n");
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  nlohmann::ordered_json timings = {{"seconds", seconds},       {"threads", threads},
                                    {"ranks", session.size()},  {"cases_run", pending_count},
                                    {"cases_resumed", resumed}, {"executions", executions.load()}};
  WriteTextAtomically(folder->path() / "timings.json", timings.dump(2) + "\n");
  if (args.figures) MakeFigures(folder->path(), "plot_sweep.py");
  folder->Commit();
  const long failed = summary["failed"].get<long>();
  std::cerr << "run sweep " << context.study << ": " << count << " cases (" << resumed
            << " resumed, " << pending_count << " run now, " << failed << " failed), "
            << executions.load() << " executions simulated in " << static_cast<long>(seconds)
            << " s; results in " << out.string() << std::endl;
  return failed > 0 ? kCasesFailedExit : 0;
}

}  // namespace repmon::experiments
