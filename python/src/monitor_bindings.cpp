// Density estimates, distances, the CUSUM, the monitoring pipeline and the weighting, on numpy
// arrays. Contiguous float64 arrays are read in place (Eigen::Ref); others are converted once.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bindings.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/data_commands.hpp"
#include "repmon/experiments/execution_rows.hpp"
#include "repmon/experiments/score_command.hpp"
#include "repmon/experiments/weights_command.hpp"
#include "repmon/experiments/weights_fit.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/distance.hpp"
#include "repmon/monitor/pipeline.hpp"
#include "repmon/monitor/pooled_design.hpp"
#include "repmon/monitor/sample_distance.hpp"
#include "repmon/monitor/sech_tanh_fit.hpp"
#include "repmon/monitor/shared_grid.hpp"

namespace repmon::python {
namespace {

using Vector = Eigen::Ref<const Eigen::VectorXd>;

/// A grid given by its points, which must be equally spaced and ascending.
monitor::Grid GridOfPoints(const Eigen::VectorXd& points) {
  if (points.size() < 2) throw InputError("grid: expected at least 2 points");
  const monitor::Grid g{points(0), points(points.size() - 1), points.size()};
  for (Eigen::Index i = 0; i < points.size(); ++i) {
    if (std::abs(points(i) - g.Point(i)) > 1e-9 * (std::abs(g.Point(i)) + g.Step())) {
      throw InputError("grid: expected equally spaced points, ascending");
    }
  }
  return g;
}

monitor::DensityEstimate Density(const Vector& samples, const std::optional<Eigen::VectorXd>& grid,
                                 const py::object& bandwidth, const std::string& method,
                                 const std::optional<Eigen::VectorXd>& weights, long grid_size,
                                 const std::optional<std::pair<double, double>>& range) {
  monitor::DensityOptions options;
  options.bandwidth = BandwidthOf(bandwidth);
  options.method = monitor::ParseDensityMethod(method);
  const Eigen::VectorXd sample_weights = weights ? *weights : Eigen::VectorXd();
  py::gil_scoped_release release;
  if (grid) return monitor::EstimateDensity(samples, GridOfPoints(*grid), options, sample_weights);
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = grid_size;
  grid_options.range = range;
  const Eigen::VectorXd copy = samples;
  monitor::DensityEstimate estimate =
      monitor::EstimateOnSharedGrid(std::span(&copy, 1), options, grid_options).front();
  if (sample_weights.size() > 0) {
    estimate = monitor::EstimateDensity(samples, estimate.grid, options, sample_weights);
  }
  return estimate;
}

// Two Density objects on one grid, or two sample arrays estimated on a shared grid as
// `repmon distance` does.
double DistanceOf(const py::object& a, const py::object& b, const std::string& metric_name,
                  const py::object& bandwidth, long grid_size) {
  const monitor::Metric metric = monitor::ParseMetric(metric_name);
  if (py::isinstance<monitor::DensityEstimate>(a) && py::isinstance<monitor::DensityEstimate>(b)) {
    return monitor::Distance(a.cast<const monitor::DensityEstimate&>(),
                             b.cast<const monitor::DensityEstimate&>(), metric);
  }
  const std::vector<Eigen::VectorXd> sets = {a.cast<Eigen::VectorXd>(), b.cast<Eigen::VectorXd>()};
  monitor::DensityOptions options;
  options.bandwidth = BandwidthOf(bandwidth);
  monitor::SharedGridOptions grid_options;
  grid_options.grid_size = grid_size;
  py::gil_scoped_release release;
  const auto estimates = monitor::EstimateOnSharedGrid(sets, options, grid_options);
  return monitor::Distance(estimates[0], estimates[1], metric);
}

py::dict Cusum(const Vector& increments, std::optional<double> drift, std::optional<long> nominal,
               std::optional<long> nominal_increments, double kappa,
               std::optional<double> threshold, std::optional<double> arl,
               const std::string& arl_method, bool reset_after_alarm) {
  if (int{drift.has_value()} + int{nominal.has_value()} + int{nominal_increments.has_value()} !=
      1) {
    throw InputError("cusum: give one of drift, nominal (executions) or nominal_increments");
  }
  if (nominal && *nominal < monitor::kMinNominalExecutions) {
    throw InputError("cusum: nominal: expected at least " +
                     std::to_string(monitor::kMinNominalExecutions) + " executions");
  }
  // n nominal executions give n - 1 nominal increments, as in monitor().
  const std::optional<long> count = nominal ? std::optional(*nominal - 1) : nominal_increments;
  if (arl && (threshold || !count)) throw InputError("cusum: arl needs nominal, not threshold");
  monitor::CusumOptions options;
  options.threshold = threshold;
  options.reset_after_alarm = reset_after_alarm;
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const double nu = drift ? *drift : monitor::DriftFromNominal(increments, *count, kappa).Value();
  if (arl) {
    options.threshold = monitor::DesignThreshold(increments.head(*count), nu, *arl,
                                                 monitor::ParseArlMethod(arl_method));
  }
  const monitor::CusumResult r = monitor::RunCusum(increments, nu, options);
  py::dict out;
  out["statistic"] = r.statistic;
  out["alarm"] = Eigen::Matrix<bool, Eigen::Dynamic, 1>(r.alarm);
  out["first_alarm"] = r.first_alarm ? py::cast(*r.first_alarm) : py::none();
  out["drift"] = nu;
  out["threshold"] = options.threshold ? py::cast(*options.threshold) : py::none();
  return out;
}

// grid_size=: a point count, or "auto" (as `--grid-size auto`).
Eigen::Index GridSizeOf(const py::object& spec) {
  if (py::isinstance<py::str>(spec)) {
    if (spec.cast<std::string>() == "auto") return monitor::kAutoGridSize;
    throw InputError("grid_size: expected a point count or 'auto', found '" +
                     spec.cast<std::string>() + "'");
  }
  return spec.cast<Eigen::Index>();
}

// The values (weighted when asked), their group labels and tasks (when given), entries whose
// value or speed is NaN refused or, with missing="skip", left out.
// numpy's fixed-width unicode item: `count` UCS-4 code points, NUL-padded, as UTF-8.
std::string Utf8OfUcs4(const char* item, std::size_t count) {
  std::string out;
  for (std::size_t k = 0; k < count; ++k) {
    std::uint32_t c = 0;
    std::memcpy(&c, item + 4 * k, 4);
    if (c == 0) break;
    if (!repmon::experiments::AppendUtf8(c, out)) {
      throw repmon::InputError("a label holds an invalid code point (U+" + std::to_string(c) + ")");
    }
  }
  return out;
}

// Labels (execution ids, tasks) as text: numpy integer and fixed-width string arrays are read
// from their buffer, with no Python object per element; anything else element by element, each
// as str() gives it.
std::vector<std::string> LabelsOf(const py::sequence& labels) {
  std::vector<std::string> out;
  out.reserve(py::len(labels));
  if (py::isinstance<py::array>(labels)) {
    const auto array = py::reinterpret_borrow<py::array>(labels);
    const char kind = array.dtype().kind();
    if (array.ndim() == 1 && (kind == 'i' || kind == 'u')) {
      const auto ints = py::array_t<std::int64_t, py::array::forcecast>::ensure(array);
      if (!ints) throw InputError("labels: an integer array that does not fit 64 bits");
      for (py::ssize_t k = 0; k < ints.size(); ++k) out.push_back(std::to_string(ints.at(k)));
      return out;
    }
    if (array.ndim() == 1 && (kind == 'U' || kind == 'S')) {
      const auto contiguous = py::array::ensure(array, py::array::c_style);
      const auto width = static_cast<std::size_t>(contiguous.itemsize());
      const auto* bytes = static_cast<const char*>(contiguous.data());
      for (py::ssize_t k = 0; k < contiguous.size(); ++k) {
        const char* item = bytes + static_cast<std::size_t>(k) * width;
        out.push_back(kind == 'S' ? std::string(item, strnlen(item, width))
                                  : Utf8OfUcs4(item, width / 4));
      }
      return out;
    }
  }
  for (const py::handle label : labels) out.push_back(py::str(label));
  return out;
}

/// A call's values with the NaN entries left out (missing='skip'), and the labels of every entry
/// of the call: `rows` says which entries were kept, so a label is found by its kept index without
/// a second copy of the label column.
struct GroupedValues {
  Eigen::VectorXd data;
  std::vector<Eigen::Index> rows;  ///< the kept entries' indices in the call
  std::vector<std::string> labels;
  std::vector<std::string> tasks;  ///< one per entry of the call, or empty

  const std::string& LabelOf(std::size_t kept) const { return labels[Entry(kept)]; }
  const std::string& TaskOf(std::size_t kept) const { return tasks[Entry(kept)]; }
  std::size_t Entry(std::size_t kept) const { return static_cast<std::size_t>(rows[kept]); }
};

GroupedValues GroupedValuesOf(const Vector& values, const py::sequence& groups,
                              const std::optional<Eigen::VectorXd>& speed,
                              const std::optional<monitor::SechTanhWeighting>& weighting,
                              const std::optional<py::sequence>& tasks,
                              const std::string& missing) {
  if (weighting && !speed) throw InputError("weighting: needs speed");
  if (static_cast<Eigen::Index>(py::len(groups)) != values.size() ||
      (speed && speed->size() != values.size()) ||
      (tasks && static_cast<Eigen::Index>(py::len(*tasks)) != values.size())) {
    throw InputError("groups, speed and tasks: expected one entry per value (" +
                     std::to_string(values.size()) + ")");
  }
  const bool skip_missing =
      experiments::ParseMissingCells(missing) == experiments::MissingCells::kNaN;
  GroupedValues grouped;
  const Eigen::VectorXd weighted =
      weighting ? monitor::ApplyWeighting(values, (*weighting)(*speed)) : Eigen::VectorXd();
  const auto data = [&](Eigen::Index r) { return weighting ? weighted(r) : values(r); };
  grouped.rows.reserve(static_cast<std::size_t>(values.size()));
  for (Eigen::Index r = 0; r < values.size(); ++r) {
    if (!std::isnan(data(r)) && !(speed && std::isnan((*speed)(r)))) {
      grouped.rows.push_back(r);
    } else if (!skip_missing) {
      throw InputError("values[" + std::to_string(r) +
                       "] (or its speed) is NaN; missing='skip' leaves such entries out");
    }
  }
  grouped.data.resize(static_cast<Eigen::Index>(grouped.rows.size()));
  for (std::size_t k = 0; k < grouped.rows.size(); ++k) {
    grouped.data(static_cast<Eigen::Index>(k)) = data(grouped.rows[k]);
  }
  grouped.labels = LabelsOf(groups);
  if (tasks) grouped.tasks = LabelsOf(*tasks);
  return grouped;
}

// The kept entries grouped into executions; a refusal names the entry's index in the call.
experiments::ExecutionRows ExecutionsOf(const GroupedValues& grouped) {
  return experiments::GroupRows(
      grouped.rows.size(),
      [&](std::size_t kept) { return std::string_view(grouped.LabelOf(kept)); },
      [&](std::size_t kept) {
        return ErrorPlace::Parameter("groups[" + std::to_string(grouped.Entry(kept)) + "]");
      });
}

// Each execution's task: the same on all of its entries.
std::vector<std::string> TasksOfExecutions(const GroupedValues& grouped,
                                           const experiments::ExecutionRows& executions) {
  if (grouped.tasks.empty()) return {};
  std::vector<std::string> tasks;
  for (std::size_t j = 0; j < executions.labels.size(); ++j) {
    const auto first = static_cast<std::size_t>(executions.first_row[j]);
    const std::string& task = grouped.TaskOf(first);
    for (std::size_t k = first; k < first + static_cast<std::size_t>(executions.row_count[j]);
         ++k) {
      if (grouped.TaskOf(k) != task) {
        throw InputError("tasks: execution '" + executions.labels[j] + "' changes task from '" +
                         task + "' to '" + grouped.TaskOf(k) + "'");
      }
    }
    tasks.push_back(task);
  }
  return tasks;
}

py::dict TaskDict(const monitor::TaskFigures& task) {
  py::dict out;
  out["task"] = task.name;
  out["executions"] = task.executions;
  out["drift"] = task.drift.Value();
  out["mean"] = task.drift.mean;
  out["sd"] = task.drift.standard_deviation;
  out["grid_size"] = task.grid.size;
  return out;
}

// One entry per execution after the skipped ones, as the CLI's rows: an execution that ends no
// increment (each task's first) carries the CUSUM as it stands; a left-out one
// (on_degenerate="skip") has NaN figures and a note.
py::dict MonitorResultDict(const monitor::PipelineResult& r, std::vector<std::string> labels,
                           bool with_tasks) {
  const auto n = static_cast<Eigen::Index>(labels.size());
  const double nan = std::nan("");
  Eigen::VectorXd distance = Eigen::VectorXd::Constant(n, nan);
  Eigen::VectorXd increment = Eigen::VectorXd::Constant(n, nan);
  Eigen::VectorXd statistic = Eigen::VectorXd::Constant(n, nan);
  Eigen::Matrix<bool, Eigen::Dynamic, 1> alarm = Eigen::Matrix<bool, Eigen::Dynamic, 1>::Zero(n);
  std::vector<std::string> notes(labels.size());
  for (const auto& [position, why] : r.left_out) notes[position] = "left out: " + why;
  const std::vector<long> increment_of = monitor::IncrementOfEachExecution(r);
  double carried = r.cusum_before;
  bool carried_alarm = r.alarm_before;
  for (std::size_t m = 0; m < r.monitored.size(); ++m) {
    const auto j = static_cast<Eigen::Index>(r.monitored[m]);
    distance(j) = r.distance_to_reference(static_cast<Eigen::Index>(m));
    if (increment_of[m] >= 0) {
      const Eigen::Index k = increment_of[m];
      increment(j) = r.increments(k);
      carried = r.cusum.statistic(k);
      carried_alarm = r.cusum.alarm(k);
    }
    statistic(j) = carried;
    alarm(j) = carried_alarm;
  }
  py::dict out;
  out["execution"] = std::move(labels);
  out["distance_to_reference"] = distance;
  out["increment"] = increment;
  out["cusum"] = statistic;
  out["alarm"] = alarm;
  out["note"] = notes;
  if (with_tasks) {
    py::list tasks;
    for (const monitor::TaskFigures& task : r.tasks) tasks.append(TaskDict(task));
    out["tasks"] = tasks;
  } else {
    const monitor::TaskFigures& only = r.tasks.front();
    out["drift"] = only.drift.Value();
    out["mean"] = only.drift.mean;
    out["sd"] = only.drift.standard_deviation;
    out["grid_size"] = only.grid.size;
  }
  out["threshold"] = r.threshold ? py::cast(*r.threshold) : py::none();
  return out;
}

/// The summary's threshold_design entry, as `repmon monitor --summary` writes it.
py::object ThresholdDesignOf(const monitor::PipelineResult& r, std::optional<double> arl,
                             monitor::ArlMethod method) {
  nlohmann::ordered_json summary;
  experiments::AddThreshold(summary, r.threshold, arl, method);
  if (r.design) {
    std::vector<std::string> names;
    for (const monitor::TaskFigures& task : r.tasks) names.push_back(task.name);
    experiments::AddThresholdReport(summary, *r.design, names);
  }
  return py::module_::import("json").attr("loads")(summary["threshold_design"].dump());
}

/// One stream's run and the labels of its executions after the skipped ones.
struct StreamRun {
  monitor::PipelineResult result;
  std::vector<std::string> labels;
  bool with_tasks = false;
};

StreamRun RunStream(const Vector& values, const py::sequence& groups,
                    const std::optional<Eigen::VectorXd>& speed,
                    const std::optional<monitor::SechTanhWeighting>& weighting,
                    const std::optional<py::sequence>& tasks, const std::string& missing,
                    const monitor::PipelineOptions& options) {
  const GroupedValues grouped = GroupedValuesOf(values, groups, speed, weighting, tasks, missing);
  const experiments::ExecutionRows executions = ExecutionsOf(grouped);
  const std::vector<std::string>& labels = executions.labels;
  const std::vector<Eigen::VectorXd> samples = executions.Split(grouped.data);
  const std::vector<std::string> execution_tasks = TasksOfExecutions(grouped, executions);
  StreamRun run;
  {
    py::gil_scoped_release release;
    run.result = monitor::MonitorExecutions(samples, options, labels, execution_tasks);
  }
  const auto skipped = std::min<long>(std::max(options.skip, 0L), static_cast<long>(labels.size()));
  run.labels.assign(labels.begin() + skipped, labels.end());
  run.with_tasks = tasks.has_value();
  return run;
}

py::dict RunDict(StreamRun run, const monitor::PipelineOptions& options) {
  py::dict out = MonitorResultDict(run.result, std::move(run.labels), run.with_tasks);
  out["threshold_design"] = ThresholdDesignOf(run.result, options.arl, options.arl_method);
  return out;
}

/// What a monitor call asks besides its data: the pipeline's options, the weighting and the
/// missing-value policy, made by the `_pipeline_call` binding from the keywords (their names and
/// defaults are declared there once, for `monitor` and `_monitor_pooled` alike).
struct PipelineCall {
  monitor::PipelineOptions options;
  std::optional<monitor::SechTanhWeighting> weighting;
  std::string missing;
};

/// The `_pipeline_call` binding: the keywords as the CLI's flags give them.
PipelineCall MakePipelineCall(const py::object& weighting, long skip, long nominal,
                              const std::string& reference, double kappa,
                              std::optional<double> threshold, std::optional<double> arl,
                              const std::string& arl_method, std::optional<double> arl_guarantee,
                              double arl_tolerance, long bootstrap_replicates, long design_paths,
                              std::optional<long> design_neighbours, bool reset_after_alarm,
                              const std::string& metric, const py::object& bandwidth,
                              const py::object& grid_size, const std::string& grid_policy,
                              const std::string& missing, const std::string& on_degenerate) {
  monitor::PipelineOptions options;
  options.density.bandwidth = BandwidthOf(bandwidth);
  options.grid.grid_size = GridSizeOf(grid_size);
  options.grid_policy = monitor::ParseGridPolicy(grid_policy);
  options.metric = monitor::ParseMetric(metric);
  options.skip = skip;
  options.nominal = nominal;
  options.reference = monitor::ParseReferenceKind(reference);
  options.on_degenerate = monitor::ParseDegeneratePolicy(on_degenerate);
  options.kappa = kappa;
  options.threshold = threshold;
  options.arl = arl;
  options.arl_method = monitor::ParseArlMethod(arl_method);
  options.arl_guarantee = arl_guarantee;
  options.arl_tolerance = arl_tolerance;
  options.bootstrap_replicates = bootstrap_replicates;
  options.simulation.paths = design_paths;
  options.design_neighbours = design_neighbours;
  options.reset_after_alarm = reset_after_alarm;
  return {options, WeightingOf(weighting), missing};
}

PipelineCall PipelineCallOf(const py::kwargs& keywords, const char* caller) {
  try {
    return py::module_::import("repmon._repmon")
        .attr("_pipeline_call")(**keywords)
        .cast<PipelineCall>();
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_TypeError)) throw;
    // A keyword it does not take, or a value of the wrong type: said as the caller's.
    std::string message = py::str(e.value());
    const std::string internal = "_pipeline_call()";
    if (const auto at = message.find(internal); at != std::string::npos)
      message.replace(at, internal.size(), std::string(caller) + "()");
    throw py::type_error(message);
  }
}

std::optional<Eigen::VectorXd> OptionalVector(const py::handle& value) {
  if (value.is_none()) return std::nullopt;
  return value.cast<Eigen::VectorXd>();
}

std::optional<py::sequence> OptionalSequence(const py::handle& value) {
  if (value.is_none()) return std::nullopt;
  return value.cast<py::sequence>();
}

py::dict Monitor(const Vector& values, const py::sequence& groups,
                 const std::optional<Eigen::VectorXd>& speed,
                 const std::optional<py::sequence>& tasks, const py::kwargs& keywords) {
  const PipelineCall call = PipelineCallOf(keywords, "monitor");
  return RunDict(
      RunStream(values, groups, speed, call.weighting, tasks, call.missing, call.options),
      call.options);
}

/// `repmon monitor --stream-column --design pooled` on the streams' arrays (one list entry per
/// stream, in order): every stream measured, the drift and threshold designed from all of them
/// and applied to each. {"per_stream": [one monitor's result each], "pooled_design"}.
py::dict MonitorPooled(const py::list& values, const py::list& groups, const py::list& speed,
                       const py::list& tasks, const std::vector<std::string>& names,
                       const py::kwargs& keywords) {
  PipelineCall call = PipelineCallOf(keywords, "monitor");
  monitor::PipelineOptions& options = call.options;
  options.defer_threshold = true;
  std::vector<StreamRun> runs;
  std::vector<const monitor::PipelineResult*> results;
  for (std::size_t s = 0; s < names.size(); ++s) {
    try {
      runs.push_back(RunStream(values[s].cast<Vector>(), groups[s].cast<py::sequence>(),
                               OptionalVector(speed[s]), call.weighting, OptionalSequence(tasks[s]),
                               call.missing, options));
    } catch (const InputError& e) {
      throw InputError("stream '" + names[s] + "': " + e.message(), e.where());
    }
  }
  for (const StreamRun& run : runs) results.push_back(&run.result);
  const monitor::PooledDesign design = monitor::DesignPooled(results, names, options);
  py::list per_stream;
  for (StreamRun& run : runs) {
    monitor::ApplyPooledDesign(design, options, run.result);
    per_stream.append(RunDict(std::move(run), options));
  }
  std::ostringstream warnings;
  const nlohmann::ordered_json pooled = experiments::PooledDesignJson(design, warnings);
  std::string lines = warnings.str();
  if (!lines.empty()) {
    lines.pop_back();                                     // the last line's end
    py::module_::import("warnings").attr("warn")(lines);  // a UserWarning
  }
  py::dict out;
  out["per_stream"] = per_stream;
  out["pooled_design"] = py::module_::import("json").attr("loads")(pooled.dump());
  return out;
}

monitor::DensityEstimate2D Density2D(
    const Vector& x, const Vector& y,
    const std::optional<std::pair<Eigen::VectorXd, Eigen::VectorXd>>& grid,
    const std::optional<std::pair<double, double>>& bandwidth, const std::string& method,
    const std::optional<Eigen::VectorXd>& weights, long grid_size) {
  monitor::Density2DOptions options;
  if (bandwidth) options.bandwidth = monitor::Bandwidth2D{bandwidth->first, bandwidth->second};
  options.method = monitor::ParseDensityMethod(method);
  const Eigen::VectorXd sample_weights = weights ? *weights : Eigen::VectorXd();
  py::gil_scoped_release release;
  if (grid) {
    const monitor::Grid2D g{GridOfPoints(grid->first), GridOfPoints(grid->second)};
    return monitor::EstimateDensity2D(x, y, g, options, sample_weights);
  }
  if (!options.bandwidth) options.bandwidth = monitor::ScottBandwidth2D(x, y, sample_weights);
  const monitor::Grid2D g = monitor::CoveringGrid2D(x, y, *options.bandwidth, grid_size);
  return monitor::EstimateDensity2D(x, y, g, options, sample_weights);
}

void RegisterDensity2D(py::module_& m) {
  py::class_<monitor::DensityEstimate2D>(
      m, "Density2D", "A 2-D kernel density estimate on a product grid (product Gaussian kernel)")
      .def_property_readonly(
          "x", [](const monitor::DensityEstimate2D& d) { return d.grid.x.Points(); },
          "grid points on x (the rows of density)")
      .def_property_readonly(
          "y", [](const monitor::DensityEstimate2D& d) { return d.grid.y.Points(); },
          "grid points on y (the columns of density)")
      .def_readonly("density", &monitor::DensityEstimate2D::density,
                    "density[i, j] at (x[i], y[j]); integrates to 1")
      .def_property_readonly(
          "bandwidth",
          [](const monitor::DensityEstimate2D& d) {
            return std::pair(d.bandwidth.x, d.bandwidth.y);
          },
          "(hx, hy)")
      .def_readonly("sample_count", &monitor::DensityEstimate2D::sample_count);
  m.def("density2d", &Density2D, py::arg("x"), py::arg("y"), py::arg("grid") = py::none(),
        py::kw_only(), py::arg("bandwidth") = py::none(), py::arg("method") = "binned",
        py::arg("weights") = py::none(), py::arg("grid_size") = monitor::kDefaultGrid2DSize);
  m.def(
      "distance2d",
      [](const monitor::DensityEstimate2D& p, const monitor::DensityEstimate2D& q,
         const std::string& metric) {
        return monitor::Distance2D(p, q, monitor::ParseMetric(metric));
      },
      py::arg("p"), py::arg("q"), py::arg("metric") = "hellinger");
}

void RegisterDensity(py::module_& m) {
  py::class_<monitor::DensityEstimate>(m, "Density", "A kernel density estimate on a uniform grid")
      .def_property_readonly(
          "x", [](const monitor::DensityEstimate& d) { return d.grid.Points(); }, "grid points")
      .def_readonly("density", &monitor::DensityEstimate::density, "values at x; integrate to 1")
      .def_readonly("bandwidth", &monitor::DensityEstimate::bandwidth, "kernel bandwidth")
      .def_readonly("sample_count", &monitor::DensityEstimate::sample_count)
      .def("__repr__", [](const monitor::DensityEstimate& d) {
        return "<repmon.Density of " + std::to_string(d.sample_count) + " samples on " +
               std::to_string(d.grid.size) + " points, bandwidth " + std::to_string(d.bandwidth) +
               ">";
      });
  m.def("density", &Density, py::arg("samples"), py::arg("grid") = py::none(), py::kw_only(),
        py::arg("bandwidth") = "normal", py::arg("method") = "binned",
        py::arg("weights") = py::none(), py::arg("grid_size") = monitor::kDefaultGridSize,
        py::arg("range") = py::none());
  m.def("distance", &DistanceOf, py::arg("a"), py::arg("b"), py::arg("metric") = "hellinger",
        py::kw_only(), py::arg("bandwidth") = "normal",
        py::arg("grid_size") = monitor::kDefaultGridSize);
}

}  // namespace

monitor::BandwidthSpec BandwidthOf(const py::object& bandwidth) {
  if (py::isinstance<py::str>(bandwidth))
    return monitor::ParseBandwidth(bandwidth.cast<std::string>());
  monitor::BandwidthSpec spec;
  spec.rule = monitor::BandwidthRule::kFixed;
  spec.fixed_value = bandwidth.cast<double>();
  std::string why;
  if (!spec.IsValid(&why)) throw InputError("bandwidth: " + why);
  return spec;
}

std::optional<monitor::SechTanhWeighting> WeightingOf(const py::object& weighting) {
  if (weighting.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(weighting)) {
    const auto text = weighting.cast<std::string>();
    if (text.size() > 5 && text.substr(text.size() - 5) == ".json") {
      return experiments::ReadFittedWeighting(text);
    }
    return monitor::ParseSechTanh(text);
  }
  const auto map = weighting.cast<py::dict>();
  monitor::SechTanhWeighting w;
  w.alpha = map["alpha"].cast<double>();
  w.beta = map["beta"].cast<double>();
  if (map.contains("amplitude")) w.amplitude = map["amplitude"].cast<double>();
  std::string why;
  if (!w.IsValid(&why)) throw InputError("weighting: " + why);
  return w;
}

// `repmon score` on arrays: per_stream (each stream's figures, in order of first appearance),
// fleet and auc, as its table and summary have them.
py::object Score(const std::vector<bool>& alarm, const std::vector<bool>& faulty,
                 const Vector& cusum, const std::optional<Vector>& statistic,
                 const std::optional<py::sequence>& streams, long within) {
  if (within < 0) throw InputError("expected >= 0", ErrorPlace::Parameter("within"));
  experiments::ScoreInput input;
  input.alarm = alarm;
  input.faulty = faulty;
  input.cusum = cusum;
  input.statistic =
      statistic ? Eigen::VectorXd(*statistic)
                : Eigen::VectorXd::Constant(cusum.size(), std::numeric_limits<double>::quiet_NaN());
  if (streams) input.streams = LabelsOf(*streams);
  const experiments::ScoreReport report = experiments::ScoreExecutions(input, within);
  nlohmann::ordered_json out;
  nlohmann::ordered_json per_stream = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < report.streams.size(); ++k) {
    nlohmann::ordered_json entry = {{"stream", report.streams[k]}};
    entry.update(experiments::StreamScoreJson(report.scores[k]));
    per_stream.push_back(std::move(entry));
  }
  out["per_stream"] = std::move(per_stream);
  out["fleet"] = report.fleet;
  out["auc"] = report.auc;
  return py::module_::import("json").attr("loads")(out.dump());
}

void RegisterMonitor(py::module_& m) {
  RegisterDensity(m);
  RegisterDensity2D(m);
  m.def("cusum", &Cusum, py::arg("increments"), py::kw_only(), py::arg("drift") = py::none(),
        py::arg("nominal") = py::none(), py::arg("nominal_increments") = py::none(),
        py::arg("kappa") = 3.0, py::arg("threshold") = py::none(), py::arg("arl") = py::none(),
        py::arg("arl_method") = "gamma", py::arg("reset_after_alarm") = false);
  m.def("score", &Score, py::arg("alarm"), py::arg("faulty"), py::arg("cusum"), py::kw_only(),
        py::arg("statistic") = py::none(), py::arg("streams") = py::none(), py::arg("within") = 10);
  py::class_<PipelineCall>(m, "_PipelineCall", "a monitor call's options (internal)");
  m.def("_pipeline_call", &MakePipelineCall, py::kw_only(), py::arg("weighting") = py::none(),
        py::arg("skip") = 0, py::arg("nominal") = 5, py::arg("reference") = "first",
        py::arg("kappa") = 3.0, py::arg("threshold") = py::none(), py::arg("arl") = py::none(),
        py::arg("arl_method") = monitor::ToString(monitor::PipelineOptions().arl_method),
        py::arg("arl_guarantee") = py::none(), py::arg("arl_tolerance") = 0.0,
        py::arg("bootstrap_replicates") = monitor::kDefaultBootstrapReplicates,
        py::arg("design_paths") = monitor::kDefaultDesignPaths,
        py::arg("design_neighbours") = py::none(), py::arg("reset_after_alarm") = false,
        py::arg("metric") = "hellinger", py::arg("bandwidth") = "normal",
        py::arg("grid_size") = monitor::kDefaultGridSize,
        py::arg("grid_policy") = monitor::ToString(monitor::PipelineOptions().grid_policy),
        py::arg("missing") = "error", py::arg("on_degenerate") = "error");
  m.def("monitor", &Monitor, py::arg("values"), py::arg("groups"), py::kw_only(),
        py::arg("speed") = py::none(), py::arg("tasks") = py::none());
  m.def("_monitor_pooled", &MonitorPooled, py::arg("values"), py::arg("groups"), py::arg("speed"),
        py::arg("tasks"), py::arg("names"));
  m.def(
      "sample_distances",
      [](const Vector& a, const Vector& b) {
        const monitor::SampleDistances d = monitor::SampleDistancesOf(a, b);
        py::dict out;
        out["wasserstein"] = d.wasserstein;
        out["ks"] = d.kolmogorov_smirnov;
        out["energy"] = d.energy;
        return out;
      },
      py::arg("a"), py::arg("b"));
  m.def(
      "sech_tanh_weights",
      [](const Vector& speed, double alpha, double beta, double amplitude) {
        return monitor::SechTanhWeighting{alpha, beta, amplitude}(speed);
      },
      py::arg("speed"), py::arg("alpha"), py::arg("beta"), py::arg("amplitude") = 1.0);
  m.def(
      "fit_sech_tanh",
      [](const Vector& speed, const Vector& weights) {
        const nlohmann::ordered_json fit =
            experiments::SechTanhFitJson(monitor::FitSechTanh(speed, weights));
        return py::module_::import("json").attr("loads")(fit.dump());
      },
      py::arg("speed"), py::arg("weights"));
}

}  // namespace repmon::python
