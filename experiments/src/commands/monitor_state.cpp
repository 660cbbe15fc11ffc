#include "monitor_state.hpp"

#include "repmon/error.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/json_config.hpp"

#ifndef REPMON_VERSION_STRING
#define REPMON_VERSION_STRING "unknown"
#endif

namespace repmon::experiments {

namespace {

/// 2: estimates carry overflow cells (`below`, `above`); a fleet's state has `streams`.
constexpr int kStateFormat = 2;

// The string at `key`, or empty when there is none.
std::string StringAt(const nlohmann::json& j, const char* key) {
  const auto at = j.find(key);
  return at != j.end() && at->is_string() ? at->get<std::string>() : std::string();
}

nlohmann::ordered_json GridJson(const monitor::Grid& grid) {
  return {{"size", grid.size}, {"lower", grid.lower}, {"upper", grid.upper}};
}

nlohmann::ordered_json EstimateJson(const monitor::DensityEstimate& e) {
  return {{"bandwidth", e.bandwidth},
          {"samples", e.sample_count},
          {"density", std::vector<double>(e.density.begin(), e.density.end())},
          {"below", e.below},
          {"above", e.above}};
}

nlohmann::ordered_json TaskJson(const monitor::OnlineTaskState& task) {
  return {{"task", task.name},
          {"grid", GridJson(task.reference.grid)},
          {"reference", EstimateJson(task.reference)},
          {"last", EstimateJson(task.last)},
          {"drift",
           {{"mean", task.drift.mean},
            {"standard_deviation", task.drift.standard_deviation},
            {"kappa", task.drift.kappa}}},
          {"narrowest_bandwidth_in_steps", task.narrowest_bandwidth_in_steps},
          {"executions", task.executions}};
}

// An estimate on `grid` from its JSON; InputError (caught by the caller) when malformed.
monitor::DensityEstimate EstimateOf(const nlohmann::json& j, const monitor::Grid& grid) {
  monitor::DensityEstimate e;
  e.grid = grid;
  e.bandwidth = j.at("bandwidth").get<double>();
  e.sample_count = j.at("samples").get<Eigen::Index>();
  const auto density = j.at("density").get<std::vector<double>>();
  if (static_cast<Eigen::Index>(density.size()) != grid.size) {
    throw InputError("a density does not have the grid's " + std::to_string(grid.size) + " values");
  }
  e.density = Eigen::Map<const Eigen::VectorXd>(density.data(), grid.size);
  e.below = j.at("below").get<double>();
  e.above = j.at("above").get<double>();
  const bool valid = e.density.allFinite() && (e.density.array() >= 0.0).all() && e.below >= 0.0 &&
                     e.above >= 0.0 && e.below + e.above <= 1.0;
  if (!valid) throw InputError("an estimate's values or overflow cells are not a density's");
  return e;
}

monitor::OnlineTaskState TaskOf(const nlohmann::json& j) {
  monitor::OnlineTaskState task;
  task.name = j.at("task").get<std::string>();
  monitor::Grid grid;
  grid.size = j.at("grid").at("size").get<Eigen::Index>();
  grid.lower = j.at("grid").at("lower").get<double>();
  grid.upper = j.at("grid").at("upper").get<double>();
  std::string why;
  if (!grid.IsValid(&why)) throw InputError("grid: " + why);
  task.reference = EstimateOf(j.at("reference"), grid);
  task.last = EstimateOf(j.at("last"), grid);
  task.drift.mean = j.at("drift").at("mean").get<double>();
  task.drift.standard_deviation = j.at("drift").at("standard_deviation").get<double>();
  task.drift.kappa = j.at("drift").at("kappa").get<double>();
  task.narrowest_bandwidth_in_steps = j.at("narrowest_bandwidth_in_steps").get<double>();
  task.executions = j.at("executions").get<long>();
  return task;
}

// The first setting in which `given` differs from the state's, as "--flag: made with A; this run
// gives B"; empty when all agree.
std::string SettingsDifference(const nlohmann::json& made, const nlohmann::ordered_json& given) {
  for (const auto& [key, value] : given.items()) {
    const nlohmann::json& before = made.contains(key) ? made.at(key) : nlohmann::json();
    if (nlohmann::json(value) != before) {
      return key + ": the state was made with " + before.dump() + ", this run gives " +
             value.dump() + " (a state goes on with the settings that made it)";
    }
  }
  for (const auto& [key, value] : made.items()) {  // a setting this run leaves out
    if (!given.contains(key)) {
      return key + ": the state was made with " + value.dump() +
             ", this run leaves it out (a state goes on with the settings that made it)";
    }
  }
  return "";
}

}  // namespace

nlohmann::ordered_json MonitorStateSettings(
    const MonitorCommandArgs& args, const std::optional<monitor::SechTanhWeighting>& weighting) {
  nlohmann::ordered_json s;
  s["--layout"] = ToString(args.layout);
  s["--value-column"] = args.value_column;
  s["--group-column"] = args.group_column;
  s["--speed-column"] = args.speed_column;
  s["--task-column"] = args.task_column;
  s["--missing"] = ToString(args.missing);
  s["--weighting"] = weighting ? nlohmann::ordered_json{{"alpha", weighting->alpha},
                                                        {"beta", weighting->beta},
                                                        {"amplitude", weighting->amplitude}}
                               : nlohmann::ordered_json(nullptr);
  s["--skip"] = args.skip;
  s["--nominal"] = args.nominal;
  s["--reference"] = monitor::ToString(args.reference);
  s["--on-degenerate"] = monitor::ToString(args.on_degenerate);
  s["--kappa"] = args.kappa;
  s["--threshold"] = args.threshold ? nlohmann::ordered_json(*args.threshold) : nullptr;
  s["--arl"] = args.arl ? nlohmann::ordered_json(*args.arl) : nullptr;
  s["--arl-method"] = monitor::ToString(args.arl_method);
  s["--arl-guarantee"] = args.arl_guarantee ? nlohmann::ordered_json(*args.arl_guarantee) : nullptr;
  s["--arl-tolerance"] = args.arl_tolerance;
  s["--bootstrap-replicates"] = args.bootstrap_replicates;
  s["--design-paths"] = args.design_paths;
  // Only when given, so that the states made before --where existed go on as they were.
  if (!args.where.empty()) s["--where"] = args.where;
  if (!args.stream_column.empty()) s["--stream-column"] = args.stream_column;
  s["--design-neighbours"] =
      args.design_neighbours ? nlohmann::ordered_json(*args.design_neighbours) : nullptr;
  s["--reset-after-alarm"] = args.reset_after_alarm;
  s["--metric"] = monitor::ToString(args.metric);
  s["--bandwidth"] = args.bandwidth.ToString();
  s["--grid-size"] = args.grid_size.value_or(monitor::kDefaultGridSize);
  return s;
}

namespace {

/// The JSON of a state file read from `path`: InputError unless it is a state of this version
/// made with `settings`.
nlohmann::json ReadStateFile(const std::string& path, const nlohmann::ordered_json& settings) {
  const ErrorPlace place = ErrorPlace::File(path);
  nlohmann::json j = ParseJsonText(ReadInputFile(path, kMaxMonitorStateBytes), path);
  if (!j.is_object() || StringAt(j, "format") != "repmon monitor state") {
    throw InputError("not a state written by `repmon monitor --state`", place);
  }
  const std::string version = StringAt(j, "repmon");
  if (version != REPMON_VERSION_STRING || !j.contains("version") || j["version"] != kStateFormat) {
    throw InputError("written by repmon " + (version.empty() ? std::string("?") : version) +
                         "; this is repmon " + REPMON_VERSION_STRING +
                         ", which does not go on from another version's state",
                     place);
  }
  if (!j.contains("settings")) throw InputError("not a valid monitor state (no settings)", place);
  const std::string difference = SettingsDifference(j.at("settings"), settings);
  if (!difference.empty()) throw InputError(difference, place);
  return j;
}

/// One monitor's state from its part of the file.
monitor::OnlineState StateOf(const nlohmann::json& j) {
  monitor::OnlineState state;
  for (const auto& task : j.at("tasks")) state.tasks.push_back(TaskOf(task));
  if (state.tasks.empty()) throw InputError("no tasks");
  state.threshold =
      j.at("threshold").is_null() ? std::nullopt : std::optional(j.at("threshold").get<double>());
  state.cusum = j.at("cusum").get<double>();
  state.alarm = j.at("alarm").get<bool>();
  state.executions = j.at("executions").get<long>();
  return state;
}

/// `read()`, its errors naming the state file.
template <typename Read>
auto ReadingState(const std::string& path, Read&& read) {
  try {
    return read();
  } catch (const InputError& e) {
    throw e.In(ErrorPlace::File(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("not a valid monitor state (") + e.what() + ")",
                     ErrorPlace::File(path));
  }
}

nlohmann::ordered_json StateHeader(const nlohmann::ordered_json& settings) {
  nlohmann::ordered_json j;
  j["format"] = "repmon monitor state";
  j["version"] = kStateFormat;
  j["repmon"] = REPMON_VERSION_STRING;
  j["settings"] = settings;
  return j;
}

/// One monitor's state into `j`.
void AddState(nlohmann::ordered_json& j, const monitor::OnlineState& state) {
  j["executions"] = state.executions;
  j["cusum"] = state.cusum;
  j["alarm"] = state.alarm;
  j["threshold"] = state.threshold ? nlohmann::ordered_json(*state.threshold) : nullptr;
  nlohmann::ordered_json tasks = nlohmann::ordered_json::array();
  for (const monitor::OnlineTaskState& task : state.tasks) tasks.push_back(TaskJson(task));
  j["tasks"] = tasks;
}

}  // namespace

monitor::OnlineState ReadMonitorState(const std::string& path,
                                      const nlohmann::ordered_json& settings) {
  const nlohmann::json j = ReadStateFile(path, settings);
  return ReadingState(path, [&] {
    if (j.contains("streams")) throw InputError("a fleet's state (give --stream-column)");
    return StateOf(j);
  });
}

std::vector<StreamState> ReadFleetState(const std::string& path,
                                        const nlohmann::ordered_json& settings) {
  const nlohmann::json j = ReadStateFile(path, settings);
  return ReadingState(path, [&] {
    if (!j.contains("streams")) throw InputError("one monitor's state, not a fleet's");
    std::vector<StreamState> streams;
    for (const auto& entry : j.at("streams")) {
      streams.push_back({entry.at("stream").get<std::string>(), StateOf(entry)});
    }
    return streams;
  });
}

void WriteMonitorState(const std::string& path, const nlohmann::ordered_json& settings,
                       const monitor::OnlineState& state) {
  nlohmann::ordered_json j = StateHeader(settings);
  AddState(j, state);
  WriteTextAtomically(path, j.dump(1) + "\n");
}

void WriteFleetState(const std::string& path, const nlohmann::ordered_json& settings,
                     const std::vector<StreamState>& streams) {
  nlohmann::ordered_json j = StateHeader(settings);
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const StreamState& stream : streams) {
    nlohmann::ordered_json entry = {{"stream", stream.name}};
    AddState(entry, stream.state);
    list.push_back(std::move(entry));
  }
  j["streams"] = std::move(list);
  WriteTextAtomically(path, j.dump(1) + "\n");
}

}  // namespace repmon::experiments
