#include "repmon/experiments/config_fields.hpp"

#include <cmath>
#include <sstream>

#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {
namespace {

std::string BoundText(double value) {
  return FormatNumber(value);
}

}  // namespace

std::string Bound::Text() const {
  if (IsEmpty()) return "";
  const bool has_low = std::isfinite(low), has_high = std::isfinite(high);
  std::string text;
  if (has_low && has_high) {
    text = std::string(low_open ? "(" : "[") + BoundText(low) + ", " + BoundText(high) +
           (high_open ? ")" : "]");
  } else if (has_low) {
    text = std::string(low_open ? "> " : "≥ ") + BoundText(low);
  } else if (has_high) {
    text = std::string(high_open ? "< " : "≤ ") + BoundText(high);
  }
  if (min_count == 0) return text;
  const std::string count = "≥ " + std::to_string(min_count) + " values";
  return text.empty() ? count : count + ", each " + text;
}

Bound AtLeast(double low, std::string message) {
  Bound b;
  b.low = low;
  b.message = message.empty() ? "expected at least " + BoundText(low) : std::move(message);
  return b;
}

Bound Positive() {
  Bound b;
  b.low = 0.0;
  b.low_open = true;
  b.message = "expected a value > 0";
  return b;
}

Bound NonNegative(bool list) {
  Bound b;
  b.low = 0.0;
  b.message = list ? "expected values >= 0" : "expected a value >= 0";
  return b;
}

Bound Within(double low, double high, std::string message) {
  Bound b;
  b.low = low;
  b.high = high;
  b.message = message.empty()
                  ? "expected a value in [" + BoundText(low) + ", " + BoundText(high) + "]"
                  : std::move(message);
  return b;
}

Bound Probability() {
  Bound b;
  b.low = 0.0;
  b.high = 1.0;
  b.low_open = b.high_open = true;
  b.message = "expected a probability in (0, 1)";
  return b;
}

Bound ListOf(std::size_t count, Bound each) {
  each.min_count = count;
  return each;
}

void ConfigReader::Finish(const std::function<bool(std::string*)>& is_valid) {
  object_.RejectUnknownKeys();
  std::string why;
  if (is_valid && !is_valid(&why)) object_.Fail("", why);
}

std::string ConfigReader::CountMessage(std::size_t min_count, std::size_t max_count) {
  if (min_count == max_count) return "expected " + std::to_string(min_count) + " entries";
  if (max_count == SIZE_MAX) return "expected at least " + std::to_string(min_count) + " entries";
  return "expected " + std::to_string(min_count) + " to " + std::to_string(max_count) + " entries";
}

void ConfigReader::Read(const std::string& key, double& value, const Bound& bound) {
  value = object_.Number(key, value);
  if (!bound.IsEmpty() && !bound.Holds(value)) object_.Fail(key, bound.message);
}

void ConfigReader::Read(const std::string& key, long& value, const Bound& bound) {
  value = object_.Integer(key, value);
  if (!bound.IsEmpty() && !bound.Holds(static_cast<double>(value))) {
    object_.Fail(key, bound.message);
  }
}

void ConfigReader::Read(const std::string& key, int& value, const Bound& bound) {
  long wide = value;
  Read(key, wide, bound);
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    object_.Fail(key, "expected a smaller integer");
  }
  value = static_cast<int>(wide);
}

void ConfigReader::Read(const std::string& key, std::uint64_t& value, const Bound&) {
  value = object_.Seed(key, value);
}

void ConfigReader::Read(const std::string& key, bool& value, const Bound&) {
  value = object_.Boolean(key, value);
}

void ConfigReader::Read(const std::string& key, std::string& value, const Bound&) {
  value = object_.String(key, value);
}

void ConfigReader::Read(const std::string& key, std::vector<double>& value, const Bound& bound) {
  value = object_.NumberArray(key, value);
  if (value.size() < bound.min_count) {
    object_.Fail(key, bound.min_count == 1
                          ? "expected at least one value"
                          : "expected at least " + std::to_string(bound.min_count) + " values");
  }
  if (bound.IsEmpty()) return;
  for (double v : value) {
    if (!bound.Holds(v)) object_.Fail(key, bound.message);
  }
}

void ConfigReader::Read(const std::string& key, sim::Vector2& value, const Bound&) {
  const std::vector<double> pair = object_.NumberArray(key, {value(0), value(1)}, 2);
  value = {pair[0], pair[1]};
}

void ConfigReader::Read(const std::string& key, std::array<double, 2>& value, const Bound&) {
  const std::vector<double> pair = object_.NumberArray(key, {value[0], value[1]}, 2);
  value = {pair[0], pair[1]};
}

void ConfigReader::Read(const std::string& key, nlohmann::json& value, const Bound&) {
  value = object_.Raw(key);
}

void ConfigReader::Read(const std::string& key, TaskFile& value, const Bound&) {
  value.path = object_.String(key, value.path);
  std::filesystem::path path = value.path;
  if (path.is_relative()) path = config_dir_ / path;
  value.task = LoadTask(path);
}

void ConfigReader::Read(const std::string& key, std::vector<TaskFile>& value, const Bound& bound) {
  const nlohmann::json& list = object_.Raw(key);
  if (!list.is_array() || list.size() < std::max<std::size_t>(bound.min_count, 1)) {
    object_.Fail(key, bound.min_count > 1 ? "expected an array of at least " +
                                                std::to_string(bound.min_count) + " task files"
                                          : "expected a non-empty array of task files");
  }
  value.clear();
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (!list[k].is_string())
      object_.Fail(key + "/" + std::to_string(k), "expected a task file name");
    TaskFile file{list[k].get<std::string>(), {}};
    std::filesystem::path path = file.path;
    if (path.is_relative()) path = config_dir_ / path;
    file.task = LoadTask(path);
    value.push_back(std::move(file));
  }
}

std::string KeyTable(std::span<const ConfigKey> keys) {
  std::ostringstream out;
  out << "| key | default | allowed | meaning |\n|---|---|---|---|\n";
  for (const ConfigKey& k : keys) {
    const bool quoted = k.literal && !k.default_value.empty();
    std::string meaning;
    for (char c : k.meaning) meaning += c == '|' ? std::string("\\|") : std::string(1, c);
    out << "| `" << k.key << "` | " << (quoted ? "`" + k.default_value + "`" : k.default_value)
        << " | " << k.allowed << " | " << meaning << " |\n";
  }
  return out.str();
}

}  // namespace repmon::experiments
