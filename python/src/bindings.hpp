#pragma once
// Shared pieces of the Python bindings: argument conversion and the per-area registration
// functions (module.cpp calls them).

#include <pybind11/pybind11.h>

#include <string>

#include "repmon/monitor/bandwidth.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::python {

namespace py = pybind11;

/// "normal", "silverman", "scott", "sj" or a positive number, as the CLI's --bandwidth takes it.
monitor::BandwidthSpec BandwidthOf(const py::object& bandwidth);

/// None, "sech-tanh[:ALPHA,BETA]", a mapping with alpha, beta (and amplitude), or the path of a
/// fit.json written by `repmon weights` (a str ending in .json).
std::optional<monitor::SechTanhWeighting> WeightingOf(const py::object& weighting);

void RegisterMonitor(py::module_& m);
void RegisterSimulation(py::module_& m);

}  // namespace repmon::python
