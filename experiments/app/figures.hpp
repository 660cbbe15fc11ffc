#pragma once
// Drawing a results folder's figures with the plotting scripts: the program's part, so that the
// library never runs another program. The scripts are found beside the program
// (<prefix>/bin/repmon -> <prefix>/share/repmon/scripts, and the same layout in the build tree).

#include <filesystem>

#include "repmon/experiments/run_command.hpp"

namespace repmon::app {

/// Runs /usr/bin/python3 (or $REPMON_PYTHON) on the folder's plotting script, argv-style (no
/// shell). Says on stderr when Python, matplotlib or the script is missing; never throws.
void DrawFigures(const std::filesystem::path& folder, experiments::FigureKind kind);

}  // namespace repmon::app
