#include "repmon/experiments/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "repmon/error.hpp"
#include "repmon/experiments/config_fields.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/json_config.hpp"
#include "repmon/experiments/sim_config.hpp"

namespace repmon::experiments {
namespace {

constexpr long kMaxCases = 10'000'000;

/// Integer ends with an integer step give integers, so that a range can sweep integer keys (a
/// seed, a number of runs) too.
bool IsIntegerRange(const SweepRange& range) {
  if (!range.start.is_number_integer() || !range.stop.is_number_integer()) return false;
  const double start = range.start.get<double>();
  const double stop = range.stop.get<double>();
  if (std::max(std::abs(start), std::abs(stop)) >= 9.0e15) return false;
  const double step =
      range.count == 1 ? 0.0 : (stop - start) / static_cast<double>(range.count - 1);
  return step == std::round(step);
}

/// The reference tokens of a JSON pointer ("/a/b~1c" -> "a", "b/c").
std::vector<std::string> SplitPointer(const std::string& path) {
  std::vector<std::string> tokens;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    std::string token =
        path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    for (std::size_t at = token.find('~'); at != std::string::npos; at = token.find('~', at + 1)) {
      if (at + 1 < token.size() && (token[at + 1] == '0' || token[at + 1] == '1')) {
        token.replace(at, 2, token[at + 1] == '0' ? "~" : "/");
      }
    }
    tokens.push_back(std::move(token));
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return tokens;
}

/// The checks of a swept path that need the base config; errors name the parameter's path key.
void CheckSweptPath(const SweepPlan& plan, const std::string& path, std::set<std::string>& seen,
                    const std::string& pointer) {
  auto fail = [&](const std::string& message) {
    throw InputError(message, ErrorPlace::Pointer(plan.source, pointer));
  };
  if (path.size() < 2 || path.front() != '/') {
    fail("expected a JSON pointer such as \"/density/bandwidth\", found '" + path + "'");
  }
  if (path == "/study" || path.rfind("/study/", 0) == 0 || path == "/sweep" ||
      path.rfind("/sweep/", 0) == 0) {
    fail("'" + path + "' cannot be swept");
  }
  if (!seen.insert(path).second) fail("'" + path + "' is swept twice");
  // A path inside another swept path would be set inside whatever value that one takes.
  for (const std::string& other : seen) {
    const auto& [inner, outer] =
        path.size() > other.size() ? std::pair(path, other) : std::pair(other, path);
    if (inner != outer && inner.rfind(outer + "/", 0) == 0) {
      fail("'" + inner + "' lies inside the swept '" + outer + "'");
    }
  }
  // Array elements must exist: setting "/a/6666666" below a missing "a" would create an array
  // of 6,666,667 elements (found by config_fuzz).
  try {
    const nlohmann::json::json_pointer parsed(path);
    const nlohmann::json* at = &plan.base;
    for (const std::string& token : SplitPointer(path)) {
      const bool index =
          !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
      if (at != nullptr && at->is_array()) {
        if (!index || std::stoull(token) >= at->size()) {
          fail("'" + path + "' names an array element the config does not have");
        }
        at = &(*at)[std::stoull(token)];
      } else if (at != nullptr && at->is_object()) {
        const auto it = at->find(token);
        at = it == at->end() ? nullptr : &*it;
      } else if (at == nullptr && (index || token == "-")) {
        fail("'" + path + "' would create an array; array elements must exist in the config");
      } else if (at != nullptr && !at->is_null()) {
        fail("'" + path + "' does not lead to a settable place in the config");
      }
    }
    nlohmann::json probe = plan.base;
    probe[parsed] = nullptr;
  } catch (const nlohmann::json::exception&) {
    fail("'" + path + "' does not lead to a settable place in the config");
  } catch (const std::out_of_range&) {
    fail("'" + path + "' names an array element the config does not have");
  }
}

/// The sweep section as run: every parameter as given, and the flags.
nlohmann::json ResolvedSection(const SweepPlan& plan) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const SweepParameter& p : plan.parameters) parameters.push_back(p.Resolved());
  return {{"parameters", parameters},
          {"common_random_numbers", plan.common_random_numbers},
          {"keep_case_outputs", plan.keep_case_outputs}};
}

}  // namespace

bool HasSweep(const nlohmann::json& config) {
  return config.is_object() && config.contains("sweep");
}

SweepPlan ParseSweepPlan(const nlohmann::json& config, const std::string& source) {
  SweepPlan plan;
  plan.source = source;
  plan.base = config;
  plan.base.erase("sweep");
  ConfigReader reader(JsonObject(config.at("sweep"), source, "/sweep"), {});
  SweepSection section;
  DescribeSweep(reader, section);
  reader.Finish({});
  std::set<std::string> seen;
  long cases = 1;
  for (std::size_t i = 0; i < section.parameters.size(); ++i) {
    const SweepParameterSection& given = section.parameters[i];
    const std::string pointer = "/sweep/parameters/" + std::to_string(i);
    CheckSweptPath(plan, given.path, seen, pointer + "/path");
    SweepParameter p{given.path, {}, given.range, false};
    if (given.values) p.listed.assign(given.values->begin(), given.values->end());
    if (given.range) p.integer_range = IsIntegerRange(*given.range);
    cases *= p.Count();
    if (cases > kMaxCases) {
      throw InputError("more than 10,000,000 cases",
                       ErrorPlace::Pointer(source, "/sweep/parameters"));
    }
    plan.parameters.push_back(std::move(p));
  }
  plan.common_random_numbers = section.common_random_numbers;
  plan.keep_case_outputs = section.keep_case_outputs;
  plan.section = ResolvedSection(plan);

  // The master seed is the base config's (its type is checked again when each case is read).
  const auto seed = plan.base.find("seed");
  if (seed != plan.base.end()) {
    if (!IsSeedValue(*seed)) {
      throw InputError("expected an integer in [0, 2^64)", ErrorPlace::Pointer(source, "/seed"));
    }
    plan.master_seed = seed->get<std::uint64_t>();
  }
  return plan;
}

long SweepParameter::Count() const {
  return range ? range->count : static_cast<long>(listed.size());
}

/// A range's values are evenly spaced, both ends included, each computed from its index (no
/// accumulated rounding) and the last set exactly, so that "stop" appears as written.
nlohmann::json SweepParameter::ValueAt(long i) const {
  if (!range) return listed[static_cast<std::size_t>(i)];
  const double start = range->start.get<double>();
  const double stop = range->stop.get<double>();
  const long count = range->count;
  const double v = count == 1       ? start
                   : i == count - 1 ? stop
                                    : start + (stop - start) * static_cast<double>(i) /
                                                  static_cast<double>(count - 1);
  if (integer_range) return static_cast<std::int64_t>(v);
  return v;
}

nlohmann::json SweepParameter::Resolved() const {
  if (!range) return {{"path", path}, {"values", listed}};
  return {{"path", path},
          {"range", {{"start", range->start}, {"stop", range->stop}, {"count", range->count}}}};
}

long SweepPlan::CaseCount() const {
  long count = 1;
  for (const auto& p : parameters) count *= p.Count();
  return count;
}

std::vector<nlohmann::json> SweepPlan::ValuesOf(long k) const {
  std::vector<nlohmann::json> values(parameters.size());
  for (std::size_t i = parameters.size(); i-- > 0;) {
    const long n = parameters[i].Count();
    values[i] = parameters[i].ValueAt(k % n);
    k /= n;
  }
  return values;
}

long SweepPlan::SweptSeedIndex() const {
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    if (parameters[i].path == "/seed") return static_cast<long>(i);
  }
  return -1;
}

std::uint64_t SweepPlan::SeedOf(long k) const {
  const long i = SweptSeedIndex();
  if (i < 0) return common_random_numbers ? master_seed : ExecutionSeed(master_seed, k);
  const nlohmann::json v = ValuesOf(k)[static_cast<std::size_t>(i)];
  if (!IsSeedValue(v)) {
    throw InputError("a swept seed must be a non-negative integer, found " + v.dump(),
                     ErrorPlace::Pointer(source, "/sweep/parameters/" + std::to_string(i)));
  }
  return v.get<std::uint64_t>();
}

nlohmann::json SweepPlan::ConfigOf(long k) const {
  nlohmann::json config = base;
  const std::vector<nlohmann::json> values = ValuesOf(k);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    config[nlohmann::json::json_pointer(parameters[i].path)] = values[i];
  }
  config["seed"] = SeedOf(k);
  return config;
}

std::string SweepPlan::Describe(long k) const {
  const std::vector<nlohmann::json> values = ValuesOf(k);
  std::string text;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    if (i > 0) text += ", ";
    text += parameters[i].path + "=" + values[i].dump();
  }
  return text;
}

std::string SweepColumnName(const std::string& path) {
  std::string name = path.substr(1);
  for (char& c : name) {
    if (c == '/') c = '.';
  }
  return name;
}

}  // namespace repmon::experiments
