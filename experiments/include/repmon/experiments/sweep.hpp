#pragma once
// A sweep: a grid (cartesian product) over config paths. Case k is the base config (the study's
// config without its "sweep" section) with each swept path set to the k-th combination of values,
// the first parameter varying slowest. Its seed derives from (master seed, k) unless the sweep
// asks for common random numbers or sweeps "/seed" itself. docs/configs.md describes the section.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace repmon::experiments {

struct SweepParameter {
  std::string path;  ///< JSON pointer into the config, e.g. "/density/bandwidth"
  std::vector<nlohmann::json> values;
};

struct SweepPlan {
  std::string source;      ///< the config file, for messages
  nlohmann::json base;     ///< the config without "sweep"
  nlohmann::json section;  ///< the "sweep" section with its defaults filled in
  std::vector<SweepParameter> parameters;
  std::uint64_t master_seed = 2012;
  bool common_random_numbers = false;  ///< every case gets the master seed
  bool keep_case_outputs = true;       ///< keep each case's folder under cases/

  long CaseCount() const;
  /// The swept values of case k, one per parameter.
  std::vector<nlohmann::json> ValuesOf(long k) const;
  /// The index of the parameter that sweeps "/seed", or -1 when the seed is not swept.
  long SweptSeedIndex() const;
  std::uint64_t SeedOf(long k) const;
  /// The complete config of case k, its "seed" set to SeedOf(k).
  nlohmann::json ConfigOf(long k) const;
  /// "/a=1, /b=normal", for messages.
  std::string Describe(long k) const;
};

bool HasSweep(const nlohmann::json& config);
/// Reads and checks the "sweep" section (strictly: unknown keys, empty value lists, bad paths
/// are InputErrors naming `source` and the JSON path). Cases themselves are checked by the study.
SweepPlan ParseSweepPlan(const nlohmann::json& config, const std::string& source);

/// CSV column name of a swept path: "/simulation/disturbances/torque_noise" ->
/// "simulation.disturbances.torque_noise".
std::string SweepColumnName(const std::string& path);

}  // namespace repmon::experiments
