#pragma once
// A sweep: a grid (cartesian product) over config paths. Case k is the base config (the study's
// config without its "sweep" section) with each swept path set to the k-th combination of values,
// the first parameter varying slowest. Its seed derives from (master seed, k) unless the sweep
// asks for common random numbers or sweeps "/seed" itself. docs/configs.md describes the section.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "repmon/experiments/config_fields.hpp"

namespace repmon::experiments {

/// The "sweep" section as written. A range is {start, stop, count}; its ends stay JSON numbers,
/// since integer ends sweep integers.
struct SweepRange {
  nlohmann::json start;
  nlohmann::json stop;
  long count = 2;
};

struct SweepParameterSection {
  std::string path;
  std::optional<nlohmann::json> values;
  std::optional<SweepRange> range;
};

struct SweepSection {
  std::vector<SweepParameterSection> parameters;
  bool common_random_numbers = false;
  bool keep_case_outputs = true;
};

template <typename A>
void DescribeSweepRange(A& a, SweepRange& r) {
  a.RequiredField("start", r.start, "first value");
  a.RequiredField("stop", r.stop, "last value, included exactly");
  a.Field("count", r.count, "evenly spaced values (at most 10,000,000)",
          Within(1, 1e7, "expected 1 to 10,000,000 values"));
  for (const auto& [key, value] : {std::pair{"start", &r.start}, std::pair{"stop", &r.stop}}) {
    a.Check(value->is_number() && std::isfinite(value->template get<double>()), key,
            "expected a finite number");
  }
}

template <typename A>
void DescribeSweep(A& a, SweepSection& s) {
  a.List("parameters", s.parameters, "the swept paths, at least one",
         [](auto& p, SweepParameterSection& parameter) {
           p.RequiredField("path", parameter.path,
                           "JSON pointer into the config (`/a/b/0/c`); objects on the way are "
                           "created, array elements must exist. `/study` and `/sweep` cannot be "
                           "swept.");
           p.OptionalField("values", parameter.values,
                           "a non-empty list of JSON values (numbers, strings, lists, objects)");
           p.OptionalSection("range", parameter.range,
                             "instead of `values`: evenly spaced, both ends included; integer "
                             "ends with a whole step give integers",
                             [](auto& r, SweepRange& range) { DescribeSweepRange(r, range); });
           p.Check(parameter.values.has_value() != parameter.range.has_value(), "values",
                   "give either \"values\" or \"range\"");
           const bool listed =
               !parameter.values || (parameter.values->is_array() && !parameter.values->empty());
           p.Check(listed, "values",
                   "expected a non-empty array, found " +
                       (parameter.values ? JsonTypeName(*parameter.values) : std::string()));
         });
  a.Check(!s.parameters.empty(), "parameters", "expected at least one swept parameter");
  a.Field("common_random_numbers", s.common_random_numbers,
          "`false`: case k is seeded from (master `seed`, k); `true`: every case gets the master "
          "seed, which removes the noise between neighbouring cases");
  a.Field("keep_case_outputs", s.keep_case_outputs,
          "keep each case's folder under `cases/`; `false` keeps only its row in `cases.csv`");
}

/// One swept path with its values: listed, or a range whose values are computed when asked for
/// (a range of 10^7 values costs no memory, and planning it stays interruptible).
struct SweepParameter {
  std::string path;                    ///< JSON pointer into the config, e.g. "/density/bandwidth"
  std::vector<nlohmann::json> listed;  ///< the values given as "values"
  std::optional<SweepRange> range;     ///< or given as "range"
  bool integer_range = false;          ///< integer ends and a whole step: the values are integers

  long Count() const;
  nlohmann::json ValueAt(long i) const;
  /// {"path", "values"} or {"path", "range"}, as the config gave it (defaults filled in).
  nlohmann::json Resolved() const;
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
