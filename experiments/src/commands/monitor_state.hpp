#pragma once
// The file `repmon monitor --state` keeps between calls: what the online pipeline needs to go on
// (per task its grid, reference and last estimate, its drift; the threshold and the CUSUM), and
// the settings that made it, which a later call must repeat.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "repmon/experiments/data_commands.hpp"
#include "repmon/monitor/pipeline.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

/// The largest state file read (a state of a few tasks on fine grids is some MB).
inline constexpr std::uintmax_t kMaxMonitorStateBytes = std::uintmax_t{1} << 30;

/// The settings of a run that a state depends on, keyed by their flag: the columns and layout,
/// the weighting as applied, and every option of the estimates, the references and the CUSUM.
nlohmann::ordered_json MonitorStateSettings(
    const MonitorCommandArgs& args, const std::optional<monitor::SechTanhWeighting>& weighting);

/// Reads a state written by WriteMonitorState; InputError naming the file for one that is not
/// a state, from another repmon version, or made with other settings (naming the flag).
monitor::OnlineState ReadMonitorState(const std::string& path,
                                      const nlohmann::ordered_json& settings);

/// Writes `state` with `settings` to `path` atomically.
void WriteMonitorState(const std::string& path, const nlohmann::ordered_json& settings,
                       const monitor::OnlineState& state);

/// One stream's monitor in a fleet's state (--stream-column with --state).
struct StreamState {
  std::string name;
  monitor::OnlineState state;
};

/// A fleet's state: one monitor per stream, in the order they first appeared over the logs.
/// InputError as for ReadMonitorState, and for one monitor's state.
std::vector<StreamState> ReadFleetState(const std::string& path,
                                        const nlohmann::ordered_json& settings);

/// Writes a fleet's state atomically.
void WriteFleetState(const std::string& path, const nlohmann::ordered_json& settings,
                     const std::vector<StreamState>& streams);

}  // namespace repmon::experiments
