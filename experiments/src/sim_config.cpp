#include "repmon/experiments/sim_config.hpp"

#include <cmath>

#include "repmon/experiments/errors.hpp"
#include "repmon/sim/random.hpp"

namespace repmon::experiments {
namespace {

sim::Vector2 Pair(JsonObject& o, const std::string& key, const sim::Vector2& fallback) {
  const auto v = o.NumberArray(key, {fallback(0), fallback(1)}, 2);
  return {v[0], v[1]};
}

void ParseFriction(JsonObject o, sim::FrictionParameters& f) {
  f.coulomb = o.Number("coulomb", f.coulomb);
  f.coulomb_temperature_rate = o.Number("coulomb_temperature_rate", f.coulomb_temperature_rate);
  f.load_coefficient = o.Number("load_coefficient", f.load_coefficient);
  f.stribeck = o.Number("stribeck", f.stribeck);
  f.stribeck_speed = o.Number("stribeck_speed", f.stribeck_speed);
  f.viscous = o.Number("viscous", f.viscous);
  f.reference_temperature = o.Number("reference_temperature", f.reference_temperature);
  f.viscous_temperature_rate = o.Number("viscous_temperature_rate", f.viscous_temperature_rate);
  f.wear_gain = o.Number("wear_gain", f.wear_gain);
  f.critical_wear = o.Number("critical_wear", f.critical_wear);
  f.wear_speed = o.Number("wear_speed", f.wear_speed);
  f.smoothing_speed = o.Number("smoothing_speed", f.smoothing_speed);
  f.load_smoothing = o.Number("load_smoothing", f.load_smoothing);
  o.RejectUnknownKeys();
  std::string why;
  if (!f.IsValid(&why)) o.Fail("", why);
}

void ParseGear(JsonObject o, sim::GearParameters& g) {
  g.ratio = o.Number("ratio", g.ratio);
  g.stiffness_high = o.Number("stiffness_high", g.stiffness_high);
  g.stiffness_low = o.Number("stiffness_low", g.stiffness_low);
  g.soft_zone = o.Number("soft_zone", g.soft_zone);
  g.damping = o.Number("damping", g.damping);
  g.nominal_load_torque = o.Number("nominal_load_torque", g.nominal_load_torque);
  o.RejectUnknownKeys();
  std::string why;
  if (!g.IsValid(&why)) o.Fail("", why);
}

void ParseMotor(JsonObject o, sim::MotorParameters& m) {
  m.inertia = o.Number("inertia", m.inertia);
  m.torque_limit = o.Number("torque_limit", m.torque_limit);
  o.RejectUnknownKeys();
  std::string why;
  if (!m.IsValid(&why)) o.Fail("", why);
}

// "joints": [ {"gear": {...}, "motor": {...}, "friction": {...}}, {...} ]
void ParsePlant(JsonObject o, sim::PlantModel& model) {
  JsonObject arm = o.Object("arm");
  const auto mass = Pair(arm, "mass", {model.arm.mass[0], model.arm.mass[1]});
  const auto length = Pair(arm, "length", {model.arm.length[0], model.arm.length[1]});
  const auto com =
      Pair(arm, "center_of_mass", {model.arm.center_of_mass[0], model.arm.center_of_mass[1]});
  const auto inertia = Pair(arm, "inertia", {model.arm.inertia[0], model.arm.inertia[1]});
  for (int i = 0; i < 2; ++i) {
    model.arm.mass[i] = mass(i);
    model.arm.length[i] = length(i);
    model.arm.center_of_mass[i] = com(i);
    model.arm.inertia[i] = inertia(i);
  }
  model.arm.payload = arm.Number("payload", model.arm.payload);
  model.arm.gravity = arm.Number("gravity", model.arm.gravity);
  arm.RejectUnknownKeys();
  std::string why;
  if (!model.arm.IsValid(&why)) arm.Fail("", why);
  auto joints = o.ObjectArray("joints", 2);
  if (joints.size() != 2) o.Fail("joints", "expected 2 joints");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    ParseGear(joints[i].Object("gear"), model.gear[i]);
    ParseMotor(joints[i].Object("motor"), model.motor[i]);
    ParseFriction(joints[i].Object("friction"), model.friction[i]);
    joints[i].RejectUnknownKeys();
  }
  o.RejectUnknownKeys();
}

void CheckWearProfile(const JsonObject& o, const sim::WearProfile& profile) {
  std::string why;
  if (!profile.IsValid(&why)) o.Fail("b", why);
}

ConditionSpec ParseCondition(JsonObject o, const ConditionSpec& fallback, bool allow_profile) {
  ConditionSpec spec = fallback;
  const std::string mode =
      o.String("mode", fallback.mode == ConditionSpec::Mode::kFixed     ? "fixed"
                       : fallback.mode == ConditionSpec::Mode::kUniform ? "uniform"
                                                                        : "profile");
  if (mode == "fixed") {
    spec.mode = ConditionSpec::Mode::kFixed;
    spec.value = o.Number("value", fallback.value);
  } else if (mode == "uniform") {
    spec.mode = ConditionSpec::Mode::kUniform;
    spec.low = o.RequiredNumber("low");
    spec.high = o.RequiredNumber("high");
    if (!(spec.low <= spec.high)) o.Fail("high", "expected high >= low");
  } else if (mode == "profile" && allow_profile) {
    spec.mode = ConditionSpec::Mode::kProfile;
    spec.profile.initial = o.Number("w0", spec.profile.initial);
    spec.profile.final = o.Number("wf", spec.profile.final);
    spec.profile.midpoint = o.Number("jm", spec.profile.midpoint);
    spec.profile.sharpness = o.Number("b", spec.profile.sharpness);
    CheckWearProfile(o, spec.profile);
  } else {
    o.Fail("mode", std::string("expected fixed, uniform") + (allow_profile ? " or profile" : "") +
                       ", found '" + mode + "'");
  }
  o.RejectUnknownKeys();
  return spec;
}

}  // namespace

sim::WearProfile ParseWearProfile(JsonObject o, const sim::WearProfile& defaults) {
  sim::WearProfile profile;
  profile.initial = o.Number("w0", defaults.initial);
  profile.final = o.Number("wf", defaults.final);
  profile.midpoint = o.Number("jm", defaults.midpoint);
  profile.sharpness = o.Number("b", defaults.sharpness);
  CheckWearProfile(o, profile);
  o.RejectUnknownKeys();
  return profile;
}

sim::Task ParseTask(JsonObject o) {
  sim::Task task;
  task.name = o.RequiredString("name");
  task.start = Pair(o, "start", task.start);
  task.max_velocity = Pair(o, "max_velocity", task.max_velocity);
  task.max_acceleration = Pair(o, "max_acceleration", task.max_acceleration);
  task.max_jerk = Pair(o, "max_jerk", task.max_jerk);
  task.initial_dwell = o.Number("initial_dwell", task.initial_dwell);
  task.duration = o.Number("duration", task.duration);
  task.ramp = o.Number("ramp", task.ramp);
  for (JsonObject& m : o.ObjectArray("moves")) {
    sim::Move move;
    move.target = Pair(m, "target", move.target);
    move.dwell = m.Number("dwell", move.dwell);
    m.RejectUnknownKeys();
    task.moves.push_back(move);
  }
  for (JsonObject& h : o.ObjectArray("harmonics")) {
    sim::Harmonic harmonic;
    harmonic.amplitude = Pair(h, "amplitude", harmonic.amplitude);
    harmonic.frequency = h.RequiredNumber("frequency");
    harmonic.phase = Pair(h, "phase", harmonic.phase);
    h.RejectUnknownKeys();
    task.harmonics.push_back(harmonic);
  }
  o.RejectUnknownKeys();
  std::string why;
  if (!task.IsValid(&why)) o.Fail("", why);
  return task;
}

sim::Task LoadTask(const std::filesystem::path& path) {
  const nlohmann::json json = ReadJsonFile(path);
  return ParseTask(JsonObject(json, path.string()));
}

sim::SimulationSetup ParseSimulationSetup(JsonObject& config) {
  sim::SimulationSetup setup;
  ParsePlant(config.Object("plant"), setup.model);
  // The controller's feedforward keeps the nominal (default) model unless told otherwise.
  if (config.Has("nominal_plant")) ParsePlant(config.Object("nominal_plant"), setup.nominal);

  JsonObject c = config.Object("controller");
  setup.controller.sample_rate = c.Number("sample_rate", setup.controller.sample_rate);
  setup.controller.position_gain = Pair(c, "position_gain", setup.controller.position_gain);
  setup.controller.speed_gain = Pair(c, "speed_gain", setup.controller.speed_gain);
  setup.controller.integral_rate = Pair(c, "integral_rate", setup.controller.integral_rate);
  setup.controller.speed_filter_cutoff =
      c.Number("speed_filter_cutoff", setup.controller.speed_filter_cutoff);
  setup.controller.feedforward = c.Boolean("feedforward", setup.controller.feedforward);
  setup.nominal_temperature = c.Number("nominal_temperature", setup.nominal_temperature);
  c.RejectUnknownKeys();
  std::string why;
  if (!setup.controller.IsValid(&why)) c.Fail("", why);

  JsonObject d = config.Object("disturbances");
  auto& dist = setup.disturbances;
  dist.encoder_counts_per_revolution =
      d.Number("encoder_counts_per_revolution", dist.encoder_counts_per_revolution);
  dist.encoder_noise = d.Number("encoder_noise", dist.encoder_noise);
  dist.torque_noise = d.Number("torque_noise", dist.torque_noise);
  dist.disturbance_sd = d.Number("disturbance_sd", dist.disturbance_sd);
  dist.disturbance_bandwidth = d.Number("disturbance_bandwidth", dist.disturbance_bandwidth);
  dist.ripple_on = d.Boolean("ripple", dist.ripple_on);
  dist.ripple.amplitude1 = d.Number("ripple_amplitude1", dist.ripple.amplitude1);
  dist.ripple.amplitude2 = d.Number("ripple_amplitude2", dist.ripple.amplitude2);
  d.RejectUnknownKeys();
  if (!dist.IsValid(&why)) d.Fail("", why);

  JsonObject i = config.Object("integrator");
  auto& in = setup.integrator;
  const std::string method = i.String("method", "adams");
  if (method == "adams")
    in.method = sim::LinearMultistepMethod::kAdams;
  else if (method == "bdf")
    in.method = sim::LinearMultistepMethod::kBdf;
  else
    i.Fail("method", "expected adams or bdf, found '" + method + "'");
  in.relative_tolerance = i.Number("relative_tolerance", in.relative_tolerance);
  in.angle_tolerance = i.Number("angle_tolerance", in.angle_tolerance);
  if (!(in.angle_tolerance > 0.0)) i.Fail("angle_tolerance", "expected a value > 0");
  in.speed_tolerance = i.Number("speed_tolerance", in.speed_tolerance);
  if (!(in.speed_tolerance > 0.0)) i.Fail("speed_tolerance", "expected a value > 0");
  in.max_steps = i.Integer("max_steps", in.max_steps);
  in.max_order = static_cast<int>(i.Integer("max_order", in.max_order));
  in.fixed_point_iteration = i.Boolean("fixed_point_iteration", in.fixed_point_iteration);
  i.RejectUnknownKeys();
  if (!in.IsValid(&why)) i.Fail("", why);
  return setup;
}

std::uint64_t ExecutionSeed(std::uint64_t master_seed, long index) {
  return sim::DeriveSeed(master_seed, static_cast<std::uint64_t>(index));
}

SimulateConfig LoadSimulateConfig(const std::filesystem::path& path) {
  const nlohmann::json json = ReadJsonFile(path);
  JsonObject o(json, path.string());
  SimulateConfig config;
  config.source = path;
  const nlohmann::json& tasks = o.Raw("tasks");
  if (!tasks.is_array() || tasks.empty())
    o.Fail("tasks", "expected a non-empty array of task files");
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    if (!tasks[k].is_string()) o.Fail("tasks/" + std::to_string(k), "expected a task file name");
    std::filesystem::path task_path = tasks[k].get<std::string>();
    if (task_path.is_relative()) task_path = path.parent_path() / task_path;
    config.tasks.push_back(LoadTask(task_path));
  }
  config.executions = o.Integer("executions", config.executions);
  if (config.executions < 1) o.Fail("executions", "expected at least 1");
  config.seed = o.Seed("seed", 1);
  config.temperature = ParseCondition(o.Object("temperature"), config.temperature, false);
  config.wear = ParseCondition(o.Object("wear"), config.wear, true);
  config.wear_joint = static_cast<int>(o.Integer("wear_joint", config.wear_joint));
  if (config.wear_joint != 1 && config.wear_joint != 2) o.Fail("wear_joint", "expected 1 or 2");
  config.setup = ParseSimulationSetup(o);
  config.output_rate = o.Number("output_rate", config.output_rate);
  const double ratio = config.setup.controller.sample_rate / config.output_rate;
  if (!(config.output_rate > 0.0) || std::abs(ratio - std::round(ratio)) > 1e-9 || ratio < 1.0) {
    o.Fail("output_rate", "expected a rate that divides the controller's sample rate");
  }
  config.setup.output_decimation = static_cast<int>(std::round(ratio));
  o.RejectUnknownKeys();
  return config;
}

sim::ExecutionConditions ConditionsOf(const SimulateConfig& config, long index) {
  sim::ExecutionConditions conditions;
  conditions.seed = ExecutionSeed(config.seed, index);
  // Conditions are drawn from their own stream of the execution's seed.
  sim::RandomStream draws(sim::DeriveSeed(conditions.seed, 100));
  auto pick = [&](const ConditionSpec& spec) {
    switch (spec.mode) {
      case ConditionSpec::Mode::kFixed:
        return spec.value;
      case ConditionSpec::Mode::kUniform:
        return spec.low + (spec.high - spec.low) * draws.Uniform();
      case ConditionSpec::Mode::kProfile:
        return spec.profile(static_cast<double>(index));
    }
    return spec.value;
  };
  conditions.temperature = pick(config.temperature);
  const double wear = pick(config.wear);
  conditions.wear = sim::Vector2::Zero();
  conditions.wear(config.wear_joint - 1) = wear;
  return conditions;
}

}  // namespace repmon::experiments
