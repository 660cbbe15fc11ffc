#pragma once
// The simulator's configuration: task files, the plant, controller, disturbances and integrator,
// and what `repmon simulate` runs. Each struct is described once (config_fields.hpp explains the
// archives); its defaults are the C++ structs' own, so docs/configs.md lists what the code uses.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "repmon/experiments/config_fields.hpp"
#include "repmon/experiments/random_streams.hpp"
#include "repmon/sim/fixed_step.hpp"
#include "repmon/sim/simulator.hpp"
#include "repmon/sim/task.hpp"
#include "repmon/sim/temperature_profile.hpp"
#include "repmon/sim/wear_profile.hpp"

namespace repmon::experiments {

template <typename A>
void DescribeTask(A& a, sim::Task& t) {
  a.RequiredField("name", t.name, "task id, written to every output row");
  a.Field("start", t.start, "arm angles at the start [rad]");
  a.Field("max_velocity", t.max_velocity, "arm-side speed limits per joint [rad/s]");
  a.Field("max_acceleration", t.max_acceleration, "[rad/s²]");
  a.Field("max_jerk", t.max_jerk, "[rad/s³]");
  a.Field("initial_dwell", t.initial_dwell, "at rest before the first move [s]");
  a.Field("duration", t.duration, "length of the harmonic part [s] (needs > 2 `ramp`)");
  a.Field("ramp", t.ramp, "fade-in and fade-out of the harmonic part [s]");
  a.List("moves", t.moves, "minimum-jerk moves from rest to rest, in order",
         [](auto& m, sim::Move& move) {
           m.Field("target", move.target, "arm angles to reach [rad]");
           m.Field("dwell", move.dwell, "at rest after arriving [s]");
         });
  a.List("harmonics", t.harmonics, "sinusoids added after the moves",
         [](auto& h, sim::Harmonic& harmonic) {
           h.Field("amplitude", harmonic.amplitude, "[rad] per joint");
           h.RequiredField("frequency", harmonic.frequency, "[Hz]");
           h.Field("phase", harmonic.phase, "[rad] per joint");
         });
}

template <typename A>
void DescribeWearProfile(A& a, sim::WearProfile& p) {
  a.Field("w0", p.initial, "wear before the transition (Eq. 9)");
  a.Field("wf", p.final, "wear after it");
  a.Field("jm", p.midpoint, "execution index of the midpoint");
  a.Field("b", p.sharpness, "steepness");
  std::string why;
  a.Check(p.IsValid(&why), "b", why);
}

template <typename A>
void DescribeTemperatureProfile(A& a, sim::TemperatureProfile& p) {
  a.Field("ambient", p.ambient, "at the first execution, before the warm-up [°C]");
  a.Field("warmup_rise", p.warmup_rise, "the warm-up's rise once settled [°C]");
  a.Field("warmup_time_constant", p.warmup_time_constant, "of the warm-up's exponential [s]");
  a.Field("daily_amplitude", p.daily_amplitude, "half the daily swing [°C]");
  a.Field("daily_period", p.daily_period, "[s]");
  a.Field("peak_time", p.peak_time, "time of day of the daily maximum [s]");
  a.Field("start_time", p.start_time, "time of day of the first execution [s]");
  a.Field("cycle_time", p.cycle_time, "between the starts of two executions [s]");
  std::string why;
  a.Check(p.IsValid(&why), "cycle_time", why);
}

template <typename A>
void DescribeArm(A& a, sim::ArmParameters& arm) {
  a.Field("mass", arm.mass, "link masses [kg]");
  a.Field("length", arm.length, "link lengths [m]");
  a.Field("center_of_mass", arm.center_of_mass, "from the joint [m]");
  a.Field("inertia", arm.inertia, "about the centre of mass [kg m²]");
  a.Field("payload", arm.payload, "point mass at the tip [kg]");
  a.Field("gravity", arm.gravity, "[m/s²]");
}

template <typename A>
void DescribeGear(A& a, sim::GearParameters& g) {
  a.Field("ratio", g.ratio, "gear ratio");
  a.Field("stiffness_high", g.stiffness_high, "far from zero deflection [N m/rad], motor side");
  a.Field("stiffness_low", g.stiffness_low, "at zero deflection [N m/rad]");
  a.Field("soft_zone", g.soft_zone, "width of the soft zone [rad], motor side");
  a.Field("damping", g.damping, "[N m s/rad], motor side");
  a.Field("nominal_load_torque", g.nominal_load_torque,
          "arm-side torque that normalises the load [N m]");
}

template <typename A>
void DescribeMotor(A& a, sim::MotorParameters& m) {
  a.Field("inertia", m.inertia, "rotor inertia [kg m²]");
  a.Field("torque_limit", m.torque_limit, "[N m]");
}

template <typename A>
void DescribeFriction(A& a, sim::FrictionParameters& f) {
  a.Field("coulomb", f.coulomb, "Coulomb level at no load and the reference temperature [N m]");
  a.Field("coulomb_temperature_rate", f.coulomb_temperature_rate,
          "Coulomb level falls as exp(-rate (T - T_ref)) [1/°C]");
  a.Field("load_coefficient", f.load_coefficient, "Coulomb growth per unit normalised load");
  a.Field("stribeck", f.stribeck, "extra breakaway torque at standstill [N m]");
  a.Field("stribeck_speed", f.stribeck_speed, "Stribeck speed [rad/s]");
  a.Field("viscous", f.viscous, "viscous coefficient at the reference temperature [N m s/rad]");
  a.Field("reference_temperature", f.reference_temperature, "[°C]");
  a.Field("viscous_temperature_rate", f.viscous_temperature_rate,
          "viscous coefficient falls as exp(-rate (T - T_ref)) [1/°C]");
  a.Field("wear_gain", f.wear_gain, "added torque at critical wear at its peak speed [N m]");
  a.Field("critical_wear", f.critical_wear, "the wear level `wear_gain` refers to");
  a.Field("wear_speed", f.wear_speed, "speed where the wear term peaks [rad/s]");
  a.Field("smoothing_speed", f.smoothing_speed, "sign smoothed as tanh(v / this) [rad/s]");
  a.Field("load_smoothing", f.load_smoothing, "|τ_l| smoothed as sqrt(τ_l² + this²)");
}

/// The parameters of one joint, as they appear under "joints" in a plant section.
struct JointSection {
  sim::GearParameters gear;
  sim::MotorParameters motor;
  sim::FrictionParameters friction;
};

template <typename A>
void DescribePlant(A& a, sim::PlantModel& model) {
  a.Section(
      "arm", "", [&](auto& s) { DescribeArm(s, model.arm); },
      [&](std::string* why) { return model.arm.IsValid(why); });
  std::vector<JointSection> joints;
  for (int i = 0; i < sim::kJoints; ++i) {
    joints.push_back({model.gear[i], model.motor[i], model.friction[i]});
  }
  a.List(
      "joints", joints, "per joint: `gear`, `motor`, `friction`",
      [](auto& j, JointSection& joint) {
        j.Section(
            "gear", "", [&](auto& s) { DescribeGear(s, joint.gear); },
            [&](std::string* why) { return joint.gear.IsValid(why); });
        j.Section(
            "motor", "", [&](auto& s) { DescribeMotor(s, joint.motor); },
            [&](std::string* why) { return joint.motor.IsValid(why); });
        j.Section(
            "friction", "", [&](auto& s) { DescribeFriction(s, joint.friction); },
            [&](std::string* why) { return joint.friction.IsValid(why); });
      },
      sim::kJoints, sim::kJoints);
  for (int i = 0; i < sim::kJoints; ++i) {
    model.gear[i] = joints[static_cast<std::size_t>(i)].gear;
    model.motor[i] = joints[static_cast<std::size_t>(i)].motor;
    model.friction[i] = joints[static_cast<std::size_t>(i)].friction;
  }
}

/// The controller rate's doc, with the limit it meets after parsing (checked before any work):
/// times a task's duration, the controller samples of one execution.
inline const std::string kSampleRateDoc =
    "controller rate [Hz]; times a task's duration it gives one execution's controller "
    "samples, at most " +
    std::to_string(static_cast<long long>(sim::kMaxControllerSamples)) +
    " (kMaxControllerSamples, docs/limits.md)";

template <typename A>
void DescribeController(A& a, sim::SimulationSetup& s) {
  sim::ControllerParameters& c = s.controller;
  a.Field("sample_rate", c.sample_rate, kSampleRateDoc);
  a.Field("position_gain", c.position_gain, "per joint [1/s]");
  a.Field("speed_gain", c.speed_gain, "per joint [N m s/rad]");
  a.Field("integral_rate", c.integral_rate, "per joint [1/s]");
  a.Field("speed_filter_cutoff", c.speed_filter_cutoff, "speed estimate low-pass [rad/s]");
  a.Field("feedforward", c.feedforward, "model-based feedforward torque");
  a.Field("nominal_temperature", s.nominal_temperature,
          "temperature the feedforward's friction assumes [°C]");
}

template <typename A>
void DescribeDisturbances(A& a, sim::DisturbanceParameters& d) {
  a.Field("encoder_counts_per_revolution", d.encoder_counts_per_revolution,
          "motor encoder resolution (0: no quantisation)");
  a.Field("encoder_noise", d.encoder_noise, "angle measurement noise sd [rad]");
  a.Field("torque_noise", d.torque_noise, "torque measurement noise sd [N m]");
  a.Field("disturbance_sd", d.disturbance_sd, "torque disturbance sd [N m]");
  a.Field("disturbance_bandwidth", d.disturbance_bandwidth, "its bandwidth [Hz]");
  a.Field("ripple", d.ripple_on, "motor torque ripple on");
  a.Field("ripple_amplitude1", d.ripple.amplitude1, "ripple amplitude, joint 1 [N m]");
  a.Field("ripple_amplitude2", d.ripple.amplitude2, "ripple amplitude, joint 2 [N m]");
}

/// The integration methods, as named in configs.
TextCodec<sim::IntegrationMethod> IntegrationMethodNames();

template <typename A>
void DescribeIntegrator(A& a, sim::IntegratorOptions& in) {
  a.TextField("method", in.method,
              "\"erk\": fixed-step RK4; \"adams\" or \"bdf\": CVODE, adaptive (the rest)",
              IntegrationMethodNames());
  a.Field("steps_per_sample", in.steps_per_sample, "erk: RK4 steps per controller sample",
          Within(1, sim::kMaxStepsPerSample));
  a.Field("relative_tolerance", in.relative_tolerance, "CVODE relative tolerance");
  a.Field("angle_tolerance", in.angle_tolerance,
          "absolute tolerance on motor angles [rad] (arm side: divided by the gear ratio)",
          Positive());
  a.Field("speed_tolerance", in.speed_tolerance,
          "absolute tolerance on motor speeds [rad/s] (arm side: divided by the gear ratio)",
          Positive());
  a.Field("max_steps", in.max_steps, "CVODE steps allowed per controller sample");
  a.Field("max_order", in.max_order, "largest method order");
  a.Field("fixed_point_iteration", in.fixed_point_iteration,
          "fixed-point instead of Newton iteration");
}

/// The simulation keys a study or `repmon simulate` shares: the plant and its control, and the
/// output rate.
struct SimulationConfig {
  sim::SimulationSetup setup;
  double output_rate = 1000.0;  ///< recorded samples per second [Hz]
};

template <typename A>
void DescribeSimulation(A& a, SimulationConfig& c) {
  sim::SimulationSetup& s = c.setup;
  a.Section("plant", "the true plant (defaults: docs/model.md)",
            [&](auto& p) { DescribePlant(p, s.model); });
  a.SectionLike("nominal_plant",
                "what the controller's feedforward assumes; same form and defaults as `plant`",
                [&](auto& p) { DescribePlant(p, s.nominal); });
  a.Section(
      "controller", "", [&](auto& p) { DescribeController(p, s); },
      [&](std::string* why) { return s.controller.IsValid(why); });
  a.Section(
      "disturbances", "", [&](auto& p) { DescribeDisturbances(p, s.disturbances); },
      [&](std::string* why) { return s.disturbances.IsValid(why); });
  a.Section(
      "integrator", "", [&](auto& p) { DescribeIntegrator(p, s.integrator); },
      [&](std::string* why) { return s.integrator.IsValid(why); });
  if (s.integrator.method == sim::IntegrationMethod::kErk) {
    // Checked here at the feedforward's temperature without wear, so that a config error names
    // the config; Simulate checks again at each execution's own conditions.
    const std::string unstable =
        sim::FixedStepInstability(s.model, s.nominal_temperature, sim::Vector2::Zero(),
                                  1.0 / s.controller.sample_rate, s.integrator.steps_per_sample);
    a.Check(unstable.empty(), "integrator", unstable);
  }
  a.Field("output_rate", c.output_rate,
          "recorded samples per second [Hz]; must divide the controller rate");
  const double ratio = s.controller.sample_rate / c.output_rate;
  a.Check(c.output_rate > 0.0 && std::abs(ratio - std::round(ratio)) <= 1e-9 && ratio >= 1.0,
          "output_rate", "expected a rate that divides the controller's sample rate");
  if (ratio >= 1.0 && ratio < 1e9) s.output_decimation = static_cast<int>(std::round(ratio));
}

/// How temperature or wear is chosen for each execution.
struct ConditionSpec {
  enum class Mode { kFixed, kUniform, kRamp, kProfile } mode = Mode::kFixed;
  double value = 0.0;            ///< kFixed
  double low = 0.0, high = 0.0;  ///< kUniform: U[low, high]
  /// kRamp: linear in the execution index, `start` at the first execution, `end` at the last
  /// (a slow drift, as of a machine warming up through a shift).
  double start = 0.0, end = 0.0;
  sim::WearProfile profile;  ///< kProfile of wear: Eq. 9 over the execution index
  /// kProfile of temperature: a warm-up and a daily sinusoid over the executions' start times.
  sim::TemperatureProfile temperature_profile;

  static ConditionSpec Fixed(double value) {
    ConditionSpec spec;
    spec.value = value;
    return spec;
  }
};

/// The modes a condition may take.
TextCodec<ConditionSpec::Mode> ConditionModeNames();

/// What a condition sets, which decides what its profile is.
enum class ConditionKind { kTemperature, kWear };

template <typename A>
void DescribeCondition(A& a, ConditionSpec& c, ConditionKind kind) {
  a.TextField("mode", c.mode,
              kind == ConditionKind::kWear
                  ? "\"fixed\", \"uniform\", \"ramp\" or \"profile\" (Eq. 9)"
                  : "\"fixed\", \"uniform\", \"ramp\" or \"profile\" (warm-up and day)",
              ConditionModeNames());
  if (a.Branch(c.mode == ConditionSpec::Mode::kFixed)) a.Field("value", c.value, "mode fixed");
  if (a.Branch(c.mode == ConditionSpec::Mode::kUniform)) {
    a.RequiredField("low", c.low, "mode uniform: U[low, high]");
    a.RequiredField("high", c.high, "mode uniform");
    a.Check(c.low <= c.high, "high", "expected high >= low");
  }
  if (a.Branch(c.mode == ConditionSpec::Mode::kRamp)) {
    a.RequiredField("start", c.start, "mode ramp: at the first execution");
    a.RequiredField("end", c.end, "mode ramp: at the last, linear in between");
  }
  if (kind == ConditionKind::kWear && a.Branch(c.mode == ConditionSpec::Mode::kProfile)) {
    DescribeWearProfile(a, c.profile);
  }
  if (kind == ConditionKind::kTemperature && a.Branch(c.mode == ConditionSpec::Mode::kProfile)) {
    DescribeTemperatureProfile(a, c.temperature_profile);
  }
}

/// `repmon simulate`'s config.
struct SimulateConfig {
  std::vector<TaskFile> tasks;  ///< executions cycle through them in order
  long executions = 1;
  std::uint64_t seed = 1;
  ConditionSpec temperature = ConditionSpec::Fixed(30.0);
  ConditionSpec wear = ConditionSpec::Fixed(0.0);
  int wear_joint = 1;  ///< 1 or 2: the joint that wears
  SimulationConfig simulation;
};

template <typename A>
void DescribeSimulate(A& a, SimulateConfig& c) {
  a.RequiredField("tasks", c.tasks,
                  "task files (relative to the config); execution j runs task j mod count");
  a.Field("executions", c.executions, "how many (at most 700,000: kMaxPlannedExecutions)",
          Within(1, kMaxPlannedExecutions, "expected 1 to 700,000 executions"));
  a.Field("seed", c.seed, "master seed; execution j's seed derives from (seed, j)");
  a.Section("temperature", "[°C] per execution",
            [&](auto& s) { DescribeCondition(s, c.temperature, ConditionKind::kTemperature); });
  a.Section("wear", "per execution (profile: Eq. 9 over j)",
            [&](auto& s) { DescribeCondition(s, c.wear, ConditionKind::kWear); });
  a.Field("wear_joint", c.wear_joint, "the joint that wears (1 = axis 2, 2 = axis 3)",
          Within(1, 2, "expected 1 or 2"));
  DescribeSimulation(a, c.simulation);
}

SimulateConfig ParseSimulateConfig(const nlohmann::json& json, const std::string& source,
                                   const std::filesystem::path& config_dir);
SimulateConfig LoadSimulateConfig(const std::filesystem::path& path);

/// The conditions of execution `index` under `config` (seeded from the master seed and index).
sim::ExecutionConditions ConditionsOf(const SimulateConfig& config, long index);

/// The per-execution seed used everywhere: from a master seed and an index.
std::uint64_t ExecutionSeed(std::uint64_t master_seed, long index);

}  // namespace repmon::experiments
