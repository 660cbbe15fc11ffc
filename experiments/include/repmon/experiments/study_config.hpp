#pragma once
// The typed configs of the paper's studies (`repmon run`), each described once: the keys every
// study shares (CommonConfig) and each study's own. ParseStudyConfig is the whole validation:
// what it returns can be run.

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "repmon/experiments/config_fields.hpp"
#include "repmon/experiments/sim_config.hpp"
#include "repmon/monitor/commissioning_diagnostics.hpp"
#include "repmon/monitor/cusum.hpp"
#include "repmon/monitor/density.hpp"
#include "repmon/monitor/density2d.hpp"
#include "repmon/monitor/discriminant.hpp"
#include "repmon/monitor/threshold_design.hpp"
#include "repmon/monitor/weighting.hpp"

namespace repmon::experiments {

/// The task a study runs unless its config names one (relative to the config's folder).
inline constexpr const char* kDefaultStudyTask = "tasks/pick-and-place.json";

/// Said of every key that sets how many executions a study plans: the limits they meet together
/// after parsing, checked before any work (the refusal names the keys' JSON pointers).
inline const std::string kPlannedExecutionsDoc =
    "; with the study's other counts at most " + std::to_string(kMaxPlannedExecutions) +
    " planned executions (kMaxPlannedExecutions), their kept results within --memory-limit "
    "(docs/limits.md)";

/// Which signal a study monitors: the motor torque as measured, or weighted by the sech-tanh of
/// the motor speed.
enum class MonitoredData { kRaw, kWeighted };
TextCodec<MonitoredData> MonitoredDataNames();
/// A bandwidth rule or fixed value as text ("normal", "sj", "0.125").
TextCodec<monitor::BandwidthSpec> BandwidthNames();
TextCodec<monitor::DensityMethod> DensityMethodNames();

struct DensityConfig {
  monitor::DensityOptions options;  ///< bandwidth rule and method
  long grid_size = monitor::kDefaultGridSize;
  double grid_padding = 0.25;  ///< grid = pilot range widened by this fraction on each side
};

/// Keys every study has.
struct CommonConfig {
  std::uint64_t seed = 2012;
  SimulationConfig simulation;
  int monitored_joint = 1;  ///< monitored (and worn) joint, 1 or 2
  DensityConfig density;
  monitor::SechTanhWeighting weighting;  ///< default: the paper's alpha and beta
};

template <typename A>
void DescribeCommon(A& a, CommonConfig& c) {
  a.Field("seed", c.seed, "master seed; planned execution k's seed derives from (seed, k)");
  a.SectionLike("simulation",
                "`plant`, `nominal_plant`, `controller`, `disturbances`, `integrator`, "
                "`output_rate` as for `repmon simulate`",
                [&](auto& s) { DescribeSimulation(s, c.simulation); });
  a.Field("monitored_joint", c.monitored_joint, "the joint whose torque is monitored and wears",
          Within(1, 2, "expected 1 or 2"));
  a.Section("density", "", [&](auto& d) {
    d.TextField("bandwidth", c.density.options.bandwidth,
                "\"normal\", \"silverman\", \"scott\", \"sj\" or a positive number as text",
                BandwidthNames());
    d.TextField("method", c.density.options.method, "\"binned\" or \"exact\"",
                DensityMethodNames());
    d.Field("grid_size", c.density.grid_size, "grid points (3 to 2^20)",
            Within(monitor::kMinGridSize, monitor::kMaxGridSize,
                   "expected 3 to " + std::to_string(monitor::kMaxGridSize) + " points"));
    d.Field("grid_padding", c.density.grid_padding,
            "the grid is a pilot execution's range widened by this fraction on each side",
            Within(0.0, 10.0));
  });
  a.Section("weighting", "the sech·tanh weighting of the weighted data", [&](auto& w) {
    w.Field("alpha", c.weighting.alpha, "[s/rad]");
    w.Field("beta", c.weighting.beta, "[s/rad]");
    std::string why;
    w.Check(c.weighting.IsValid(&why), "alpha", why);
  });
}

struct WearTestConfig {
  CommonConfig common;
  TaskFile task{kDefaultStudyTask, {}};
  long executions = 33;
  long nominal_executions = 5;
  double temperature = 30.0;  ///< [deg C]
  std::optional<double> final_wear;
  std::optional<sim::WearProfile> wear_profile;
  double kappa = 3.0;
  MonitoredData data = MonitoredData::kRaw;

  /// The wear of execution j: none over the nominal executions, then the linear ramp to
  /// final_wear, or the profile of Eq. 9.
  double WearOf(long j) const;
  /// Eq. 9 with its midpoint a third into the non-nominal executions, so that the run ends with
  /// the wear levelled off: the defaults of `wear_profile`'s keys.
  sim::WearProfile DefaultProfile() const;
};

template <typename A>
void DescribeWearTest(A& a, WearTestConfig& c) {
  DescribeCommon(a, c.common);
  a.Field("task", c.task, "task file");
  a.Field("executions", c.executions, "executions in all" + kPlannedExecutionsDoc);
  a.Field("nominal_executions", c.nominal_executions, "fault-free executions that set the drift",
          AtLeast(3, "expected at least 3 (2 increments)"));
  a.Check(c.executions > c.nominal_executions, "executions",
          "expected more executions than nominal ones");
  a.Field("temperature", c.temperature, "[°C]");
  a.OptionalField("final_wear", c.final_wear,
                  "a linear wear ramp to this level at the last execution, instead of "
                  "`wear_profile`",
                  NonNegative());
  a.OptionalSection(
      "wear_profile", c.wear_profile,
      "Eq. 9 over the execution index; `jm` defaults to `nominal_executions` + "
      "⌊(`executions` − `nominal_executions`)/3⌋ (absent: this profile)",
      [](auto& p, sim::WearProfile& profile) { DescribeWearProfile(p, profile); },
      c.DefaultProfile());
  a.Check(!(c.final_wear && c.wear_profile), "final_wear",
          "give either final_wear (a linear ramp) or wear_profile, not both");
  a.Field("kappa", c.kappa, "drift ν = μ + κσ of the nominal increments (Eq. 8)");
  a.TextField("data", c.data, "\"raw\" or \"weighted\" torque", MonitoredDataNames());
}

struct MixedTasksConfig {
  CommonConfig common;
  std::vector<TaskFile> tasks;
  long executions_per_task = 150;
  /// Fault-free runs per task for its drift. Ten were too few: they put pick-and-place's
  /// nu = mu + 3 sigma at 0.0025 where 20 and 30 runs agree on 0.0032, and the envelope then
  /// strayed above 0 before the transition in 2 of 5 seeds (none of 5 with 30).
  long nominal_runs = 30;
  long mixes = 10000;
  double kappa = 3.0;
  double temperature = 30.0;
  sim::WearProfile wear_profile;
  MonitoredData data = MonitoredData::kRaw;
};

template <typename A>
void DescribeMixedTasks(A& a, MixedTasksConfig& c) {
  DescribeCommon(a, c.common);
  a.RequiredField("tasks", c.tasks, "task files, at least 2", ListOf(2));
  a.Field("executions_per_task", c.executions_per_task,
          "executions under the wear profile" + kPlannedExecutionsDoc, AtLeast(2));
  a.Field("nominal_runs", c.nominal_runs,
          "fault-free runs per task for its drift" + kPlannedExecutionsDoc, AtLeast(3));
  a.Field("mixes", c.mixes, "random mixes of the tasks' increments (at most 10^8)",
          Within(1, 1e8, "expected 1 to 100,000,000 mixes"));
  a.Field("kappa", c.kappa, "drift ν = μ + κσ (Eq. 8)");
  a.Field("temperature", c.temperature, "[°C]");
  a.Section("wear_profile", "Eq. 9 over the execution index",
            [&](auto& p) { DescribeWearProfile(p, c.wear_profile); });
  a.TextField("data", c.data, "\"raw\" or \"weighted\" torque", MonitoredDataNames());
}

/// The two-class design of the weights and detection studies: runs of one task without wear and
/// with it, each at a temperature drawn from U[temperature_low, temperature_low + delta_t].
struct ClassDesign {
  TaskFile task{kDefaultStudyTask, {}};
  long runs_per_class = 100;
  double temperature_low = 30.0;
};

template <typename A>
void DescribeClassDesign(A& a, ClassDesign& d) {
  a.Field("task", d.task, "task file");
  a.Field("runs_per_class", d.runs_per_class,
          "runs per class (and per point)" + kPlannedExecutionsDoc,
          AtLeast(2, "expected at least 2 runs per class"));
  a.Field("temperature_low", d.temperature_low, "temperatures are U[low, low + delta_t] [°C]");
}

struct WeightsConfig {
  CommonConfig common;
  ClassDesign design;
  double delta_t = 40.0;
  double fault_wear = 35.0;
  monitor::WorstCaseOptions envelope;
};

template <typename A>
void DescribeWeights(A& a, WeightsConfig& c) {
  DescribeCommon(a, c.common);
  DescribeClassDesign(a, c.design);
  a.Field("delta_t", c.delta_t, "[°C]", NonNegative());
  a.Field("fault_wear", c.fault_wear, "wear of the faulty class");
  long bins = c.envelope.bins;
  long min_samples = c.envelope.min_samples_per_bin;
  std::array<double, 2> range = {c.envelope.speed_min, c.envelope.speed_max};
  a.Field("speed_bins", bins, "speed bins of the worst-case envelope (1 to 100,000)",
          Within(1, static_cast<double>(monitor::kMaxWorstCaseBins),
                 "expected 1 to 100,000 bins (kMaxWorstCaseBins)"));
  a.Field("speed_range", range, "[rad/s]");
  a.Field("min_samples_per_bin", min_samples, "fewer samples leave a bin empty");
  c.envelope.bins = bins;
  c.envelope.min_samples_per_bin = min_samples;
  c.envelope.speed_min = range[0];
  c.envelope.speed_max = range[1];
  std::string why;
  a.Check(c.envelope.IsValid(&why), "speed_bins", why);
}

/// The false-alarm probability that sets a detector's threshold and the confidence of Pd's
/// interval, as the detection studies read them.
template <typename A>
void DescribeDetectionLevels(A& a, double& pf, double& confidence) {
  a.Field("pf", pf, "false-alarm probability of the threshold", Probability());
  a.Field("confidence", confidence, "of the Wilson interval of Pd");
  a.Check(confidence > 0.0 && confidence < 1.0, "confidence", "expected a value in (0, 1)");
}

/// The points of the paper's Fig. 6: temperature spreads 0 to 50 °C, fault sizes 5 to 50.
std::vector<double> Figure6TemperatureSpreads();
std::vector<double> Figure6FaultSizes();

/// pd-temperature (points over the temperature spread delta_t at one fault size) and pd-wear
/// (points over the fault size at one spread).
struct DetectionConfig {
  bool over_temperature = true;
  CommonConfig common;
  ClassDesign design;
  double pf = 0.01;
  double confidence = 0.95;
  std::vector<double> delta_t_points = Figure6TemperatureSpreads();
  double fault_wear = 35.0;  ///< pd-temperature
  std::vector<double> fault_wear_points = Figure6FaultSizes();
  double delta_t = 25.0;  ///< pd-wear

  /// The study's points as (delta_t, fault wear) pairs.
  std::vector<std::pair<double, double>> Points() const;
};

template <typename A>
void DescribeDetection(A& a, DetectionConfig& c) {
  DescribeCommon(a, c.common);
  DescribeClassDesign(a, c.design);
  DescribeDetectionLevels(a, c.pf, c.confidence);
  if (a.Branch(c.over_temperature)) {
    a.Field("delta_t", c.delta_t_points,
            "pd-temperature: the points' temperature spreads [°C], each point runs_per_class "
            "runs per class" +
                kPlannedExecutionsDoc,
            ListOf(1, NonNegative(true)));
    a.Field("fault_wear", c.fault_wear, "pd-temperature: wear of the faulty class",
            NonNegative(true));
  }
  if (a.Branch(!c.over_temperature)) {
    a.Field("fault_wear", c.fault_wear_points,
            "pd-wear: the points' fault sizes, each point runs_per_class runs per class" +
                kPlannedExecutionsDoc,
            ListOf(1, NonNegative(true)));
    a.Field("delta_t", c.delta_t, "pd-wear: the temperature spread [°C]", NonNegative(true));
  }
}

/// The designs of pd-temperature and pd-wear side by side, on the same kind of executions: over
/// the temperature spread at one fault size, and over the fault size at one spread.
struct Figure6Designs {
  std::vector<double> temperature_delta_t = Figure6TemperatureSpreads();
  double temperature_fault_wear = 35.0;
  std::vector<double> wear_fault_wear = Figure6FaultSizes();
  double wear_delta_t = 25.0;

  /// The points of the two designs as (delta_t, fault wear) pairs.
  std::vector<std::pair<double, double>> TemperaturePoints() const;
  std::vector<std::pair<double, double>> WearPoints() const;
  std::size_t PointCount() const { return temperature_delta_t.size() + wear_fault_wear.size(); }
  /// The largest temperature spread of either design (the pilot runs at the middle of it).
  double LargestSpread() const;
};

template <typename A>
void DescribeFigure6Designs(A& a, Figure6Designs& d) {
  a.Section("over_temperature", "the pd-temperature design", [&](auto& t) {
    t.Field("delta_t", d.temperature_delta_t, "the points' temperature spreads [°C]",
            ListOf(1, NonNegative(true)));
    t.Field("fault_wear", d.temperature_fault_wear, "wear of the faulty class", NonNegative(true));
  });
  a.Section("over_wear", "the pd-wear design", [&](auto& w) {
    w.Field("fault_wear", d.wear_fault_wear, "the points' fault sizes",
            ListOf(1, NonNegative(true)));
    w.Field("delta_t", d.wear_delta_t, "the temperature spread [°C]", NonNegative(true));
  });
}

/// 1-D against 2-D signals on the designs of pd-temperature and pd-wear, and an isolation check:
/// can the joint density of the two joints' torques tell which joint wears?
struct MultivariateConfig {
  CommonConfig common;
  ClassDesign design;
  double pf = 0.01;
  double confidence = 0.95;
  /// Points per axis of the 2-D grids (each a pilot execution's range widened by grid_padding).
  /// 128 keeps a study point's 2-D estimates at 51 MiB (100 runs per class) and their binning
  /// error small next to the executions' differences.
  long grid_size_2d = 128;
  Figure6Designs designs;
  long isolation_runs = 100;  ///< per class: without wear, joint 1 worn, joint 2 worn
  double isolation_delta_t = 25.0;
  double isolation_fault_wear = 35.0;
  /// The marginal rule names a joint only when its standardised distance exceeds this.
  double isolation_z_threshold = 3.0;
};

template <typename A>
void DescribeMultivariate(A& a, MultivariateConfig& c) {
  DescribeCommon(a, c.common);
  DescribeClassDesign(a, c.design);
  DescribeDetectionLevels(a, c.pf, c.confidence);
  a.Field("grid_size_2d", c.grid_size_2d, "points per axis of the 2-D grids (3 to 2048)",
          Within(monitor::kMinGridSize, monitor::kMaxSquareGrid2DSize,
                 "expected 3 to " + std::to_string(monitor::kMaxSquareGrid2DSize) +
                     " points per axis"));
  DescribeFigure6Designs(a, c.designs);
  a.Section(
      "isolation", "wear on joint 1 or on joint 2: which one does the data point to?",
      [&](auto& i) {
        i.Field(
            "runs_per_class", c.isolation_runs,
            "runs without wear, with joint 1 worn and with joint 2 worn" + kPlannedExecutionsDoc,
            AtLeast(3, "expected at least 3 runs per class"));
        i.Field("delta_t", c.isolation_delta_t, "the temperature spread [°C]", NonNegative(true));
        i.Field("fault_wear", c.isolation_fault_wear, "wear of the worn joint", NonNegative(true));
        i.Field("z_threshold", c.isolation_z_threshold,
                "the marginal rule names no joint unless one's standardised distance to "
                "the nominal runs exceeds this",
                NonNegative(true));
      });
}

/// The paper's detector against other distances and classical features, on the same executions
/// of both Fig. 6 designs.
struct BenchmarkConfig {
  CommonConfig common;
  ClassDesign design;
  double pf = 0.01;
  double confidence = 0.95;
  Figure6Designs designs;
  /// Bins of the speed-binned mean torque, equal over the pilot execution's speeds (the 5 % at
  /// each end of its range left out, where a bin would hold a handful of samples).
  long speed_bins = 8;
};

template <typename A>
void DescribeBenchmark(A& a, BenchmarkConfig& c) {
  DescribeCommon(a, c.common);
  DescribeClassDesign(a, c.design);
  DescribeDetectionLevels(a, c.pf, c.confidence);
  DescribeFigure6Designs(a, c.designs);
  a.Field("speed_bins", c.speed_bins, "bins of the speed-binned mean torque (1 to 100)",
          Within(1, 100, "expected 1 to 100 bins"));
}

TextCodec<monitor::ArlMethod> ArlMethodNames();

/// The task and temperature of the alarms and in-control studies' sequences: `start_time` is
/// the earliest sequence's, each starting up to `start_time_spread` later.
template <typename A>
void DescribeSequences(A& a, TaskFile& task, sim::TemperatureProfile& temperature,
                       double& start_time_spread) {
  a.Field("task", task, "task file");
  a.Section("temperature_profile",
            "every sequence's temperature; `start_time` is the earliest sequence's",
            [&](auto& t) { DescribeTemperatureProfile(t, temperature); });
  a.Field("start_time_spread", start_time_spread,
          "each sequence starts U[0, this) after `start_time` [s]", NonNegative());
}

/// The Gandy-Kvaløy guarantee a study gives its consecutive monitors' thresholds.
struct StudyGuarantee {
  double coverage = 0.0;   ///< `arl_guarantee`: P(conditional ARL >= the aim); 0: none
  double tolerance = 0.0;  ///< the aim is (1 - this) x the target
  long replicates = monitor::kDefaultBootstrapReplicates;

  /// The design's options, with the study's drift factor and simulation.
  monitor::GuaranteeOptions Options(double kappa,
                                    const monitor::SimulationDesignOptions& simulation) const {
    monitor::GuaranteeOptions options;
    options.coverage = coverage;
    options.tolerance = tolerance;
    options.replicates = replicates;
    options.kappa = kappa;
    options.simulation = simulation;
    return options;
  }
};

/// The guarantee's keys, alike in every study that offers it; `coverage_doc` says what the
/// coverage is of.
template <typename A>
void DescribeGuarantee(A& a, StudyGuarantee& g, const std::string& coverage_doc) {
  a.Field("arl_guarantee", g.coverage, coverage_doc,
          Within(0.0, 1.0, "expected 0 (none) or a probability in (0, 1)"));
  a.Check(g.coverage < 1.0, "arl_guarantee", "expected a probability below 1");
  a.Field("arl_tolerance", g.tolerance, "the guarantee aims at (1 - this) × the target",
          Within(0.0, 0.99));
  a.Field("bootstrap_replicates", g.replicates, "of the guarantee (10 to 100,000)",
          Within(10, static_cast<double>(monitor::kMaxBootstrapReplicates),
                 "expected 10 to 100,000 replicates"));
}

/// Alarms on long runs: sequences of executions at a temperature that follows a warm-up and the
/// day, faults switched on at a random execution, CUSUMs with thresholds designed for in-control
/// average run lengths; the measured run lengths, the detection delays, and which joint alarms.
struct AlarmsConfig {
  CommonConfig common;
  TaskFile task{kDefaultStudyTask, {}};
  /// Its start_time is the earliest sequence's; each sequence starts start_time_spread later at
  /// most (uniform), so that the sequences meet the day at different hours.
  sim::TemperatureProfile temperature;
  double start_time_spread = 12.0 * 3600.0;
  long sequences = 12;
  long executions = 500;         ///< per sequence, fault-free throughout
  long commissioning = 60;       ///< executions that set references, drifts, thresholds
  long commissioning_start = 0;  ///< the first of them (0: inside the warm-up)
  long earliest_onset = 100;     ///< faults start uniformly in [this, executions - horizon]
  long horizon = 100;  ///< executions simulated from a fault's onset; later alarms censored
  std::vector<double> fault_sizes = {10.0, 25.0, 50.0};
  /// The gradual fault: Eq. 9 from 0 to the fault size over the executions after the onset.
  double profile_midpoint = 30.0;
  double profile_sharpness = 1.0;
  std::vector<double> arl = {200.0, 1000.0};  ///< in-control average run lengths [executions]
  monitor::ArlMethod arl_method = monitor::ArlMethod::kGamma;
  StudyGuarantee guarantee;  ///< with the resampled method only; none by default
  long arl_states = monitor::kDefaultChainStates;  ///< of the design's Markov chain
  /// Not the paper's 3: with nu = mu + 3 sigma a CUSUM on gamma-like statistics can run more
  /// than 200 executions between false alarms even at a threshold of 0 (251 for one monitor of
  /// the quick variant), and the design refuses the target. A drift one sd above the mean
  /// leaves the threshold the room to set either target.
  double kappa = 1.0;
  double confidence = 0.95;  ///< of the measured run length's interval
  long speed_bins = 8;       ///< of the speed-binned mean torque, as in `benchmark`
};

template <typename A>
void DescribeAlarms(A& a, AlarmsConfig& c) {
  DescribeCommon(a, c.common);
  DescribeSequences(a, c.task, c.temperature, c.start_time_spread);
  a.Field("sequences", c.sequences,
          "fault-free sequences, each the base of the fault runs" + kPlannedExecutionsDoc,
          AtLeast(1));
  a.Field("executions", c.executions,
          "per sequence; planned in all: `sequences` × (`executions` + 2 × fault sizes × "
          "`horizon`)" +
              kPlannedExecutionsDoc);
  a.Field("commissioning", c.commissioning,
          "executions of a sequence from `commissioning_start` on: the consecutive statistics "
          "take drift and threshold from all of their increments; the reference statistics take "
          "their reference from the first half and drift and threshold from the second",
          AtLeast(6, "expected at least 6 executions (3 per half)"));
  a.Field("commissioning_start", c.commissioning_start,
          "the first commissioning execution (0: inside the warm-up; three warm-up time constants "
          "commission past it); the executions before it are simulated but not monitored",
          AtLeast(0));
  a.Field("earliest_onset", c.earliest_onset, "a fault's earliest onset (execution index)");
  a.Check(c.earliest_onset > c.commissioning_start + c.commissioning, "earliest_onset",
          "expected an onset after the commissioning executions "
          "(commissioning_start + commissioning)");
  a.Field("horizon", c.horizon, "executions simulated from a fault's onset" + kPlannedExecutionsDoc,
          AtLeast(1));
  a.Check(c.earliest_onset + c.horizon <= c.executions, "horizon",
          "expected earliest_onset + horizon <= executions");
  a.Field("fault_sizes", c.fault_sizes, "wear of the step and the final wear of the profile",
          ListOf(1, NonNegative(true)));
  a.Section("fault_profile", "the gradual fault (Eq. 9 over the executions after the onset)",
            [&](auto& p) {
              p.Field("jm", c.profile_midpoint, "its midpoint after the onset [executions]",
                      NonNegative(true));
              p.Field("b", c.profile_sharpness, "steepness", Positive());
            });
  a.Field("arl", c.arl, "in-control average run lengths to design thresholds for",
          ListOf(1, Within(2.0, 1e7, "expected 2 to 10^7 executions")));
  a.TextField("arl_method", c.arl_method,
              "\"resampled\" (the commissioning executions resampled: docs/method.md), "
              "\"gamma\", \"empirical\" or \"gaussian\" (the statistics taken as i.i.d.)",
              ArlMethodNames());
  DescribeGuarantee(a, c.guarantee,
                    "with \"resampled\": probability that a consecutive monitor's threshold "
                    "reaches the target (the Gandy-Kvaløy bootstrap; 0: not guaranteed)");
  a.Check(c.guarantee.coverage == 0.0 || c.arl_method == monitor::ArlMethod::kResampled,
          "arl_guarantee", "expected \"arl_method\": \"resampled\" with a guarantee");
  a.Field("arl_states", c.arl_states,
          "states of the Markov chain that designs the thresholds (50 to 2,000; each chain "
          "solve costs their cube)",
          Within(50, 2000, "expected 50 to 2,000 states"));
  a.Field("kappa", c.kappa, "drift ν = μ + κσ of the commissioning statistics (Eq. 8)");
  a.Field("confidence", c.confidence, "of the measured run length's interval");
  a.Check(c.confidence > 0.0 && c.confidence < 1.0, "confidence", "expected a value in (0, 1)");
  a.Field("speed_bins", c.speed_bins,
          "bins of the speed-binned mean torque (1 to 100, fewer than half the commissioning)",
          Within(1, 100, "expected 1 to 100 bins"));
  // The reference statistic's covariance comes from the commissioning's first half: with no more
  // executions than bins it is singular, and the distances blow up along its null space.
  a.Check(c.commissioning / 2 > c.speed_bins, "speed_bins",
          "expected fewer speed bins than half the commissioning executions");
}

/// In-control run lengths of the threshold designs: fault-free sequences at a temperature past
/// its warm-up, cut into commissioning windows; each window designs a drift and a threshold per
/// monitor, design and target, and the chart runs on the other sequences (held out) to measure
/// that commissioning's conditional in-control ARL.
/// The shortest in-control window: the reference statistics' diagnostics judge its second half,
/// which needs monitor::kMinDiagnosedValues values.
inline constexpr long kMinInControlWindow = 2 * monitor::kMinDiagnosedValues;

struct InControlConfig {
  CommonConfig common;
  TaskFile task{kDefaultStudyTask, {}};
  /// As in `alarms`: start_time is the earliest sequence's, each starts up to the spread later.
  sim::TemperatureProfile temperature;
  double start_time_spread = 12.0 * 3600.0;
  long sequences = 12;
  long executions = 9200;   ///< per sequence: 100 run lengths at ARL 1,000 held out
  long settle = 90;         ///< executions before the first window (three warm-up time constants)
  long commissioning = 60;  ///< the short windows: every design, the guarantee too
  long long_commissioning = 500;  ///< the long windows (0: none): all but the guarantee
  long windows = 3;               ///< per sequence and window length, one after another
  std::vector<double> arl = {200.0, 1000.0};
  StudyGuarantee guarantee{0.9};  ///< of the guaranteed design on the short windows
  long design_paths = monitor::kDefaultDesignPaths;
  long arl_states = monitor::kDefaultChainStates;  ///< of the gamma design's Markov chain
  double kappa = 1.0;                              ///< as in `alarms`
  double confidence = 0.95;
  long speed_bins = 8;
};

template <typename A>
void DescribeInControl(A& a, InControlConfig& c) {
  DescribeCommon(a, c.common);
  DescribeSequences(a, c.task, c.temperature, c.start_time_spread);
  a.Field("sequences", c.sequences,
          "fault-free sequences; a window's chart runs on all the others (at least 2)" +
              kPlannedExecutionsDoc,
          AtLeast(2));
  a.Field("executions", c.executions, "per sequence" + kPlannedExecutionsDoc, AtLeast(2));
  a.Field("settle", c.settle, "executions of a sequence before its first window", AtLeast(0));
  a.Field("commissioning", c.commissioning,
          "executions of a short window: the gamma, resampled, exchangeable and guaranteed "
          "designs",
          AtLeast(kMinInControlWindow, "expected at least " + std::to_string(kMinInControlWindow) +
                                           " executions (the diagnostics judge each half)"));
  a.Field("long_commissioning", c.long_commissioning,
          "executions of a long window: the gamma, resampled and exchangeable designs (0: no long "
          "windows)",
          AtLeast(0));
  a.Check(c.long_commissioning == 0 || c.long_commissioning >= kMinInControlWindow,
          "long_commissioning",
          "expected 0 or at least " + std::to_string(kMinInControlWindow) + " executions");
  a.Field("windows", c.windows, "windows per sequence and length, one after another from `settle`",
          AtLeast(1));
  a.Check(c.settle + c.windows * std::max(c.commissioning, c.long_commissioning) <= c.executions,
          "windows", "expected settle + windows × the longest window <= executions");
  a.Field("arl", c.arl, "in-control average run lengths to design thresholds for",
          ListOf(1, Within(2.0, 1e7, "expected 2 to 10^7 executions")));
  DescribeGuarantee(a, c.guarantee,
                    "probability that a short window's guaranteed threshold reaches the target "
                    "(0: no guaranteed design)");
  a.Field("design_paths", c.design_paths, "simulated paths of a resampled design (100 to 10^7)",
          Within(100, static_cast<double>(monitor::kMaxDesignPaths), "expected 100 to 10^7 paths"));
  a.Field("arl_states", c.arl_states, "states of the gamma design's Markov chain (50 to 2,000)",
          Within(50, 2000, "expected 50 to 2,000 states"));
  a.Field("kappa", c.kappa, "drift ν = μ + κσ of the commissioning statistics (Eq. 8)");
  a.Field("confidence", c.confidence, "of the pooled run length's interval");
  a.Check(c.confidence > 0.0 && c.confidence < 1.0, "confidence", "expected a value in (0, 1)");
  a.Field("speed_bins", c.speed_bins,
          "bins of the speed-binned mean torque (1 to 100, fewer than half a window)",
          Within(1, 100, "expected 1 to 100 bins"));
  a.Check(c.commissioning / 2 > c.speed_bins, "speed_bins",
          "expected fewer speed bins than half the short window's executions");
}

using StudyConfig =
    std::variant<WearTestConfig, MixedTasksConfig, WeightsConfig, DetectionConfig,
                 MultivariateConfig, BenchmarkConfig, AlarmsConfig, InControlConfig>;

/// Reads a study config (its "study" key picks the study); task files are read relative to
/// `config_dir`. Bad input throws InputError naming `source` and the JSON pointer.
StudyConfig ParseStudyConfig(const nlohmann::json& json, const std::string& source,
                             const std::filesystem::path& config_dir);

/// "wear-test", "mixed-tasks", "weights", "pd-temperature", "pd-wear", "multivariate" or
/// "benchmark", "alarms" or "in-control".
std::string StudyName(const StudyConfig& config);

/// The resolved config: every key with the value used ("study" first).
nlohmann::ordered_json ResolvedConfig(const StudyConfig& config);

/// The keys of one study's config (its own keys only; `common` lists the shared ones).
std::vector<ConfigKey> StudyKeys(const std::string& study);
std::vector<ConfigKey> CommonKeys();

}  // namespace repmon::experiments
