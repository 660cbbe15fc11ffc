#pragma once
// The field lists of repmon's config structs, and what is done with them. Each config struct has
// one description, a function template `Describe(Archive& a, Config& c)` that names every field
// once with its default (the struct's in-class value), its meaning and its check:
//
//   a.Field("runs_per_class", c.runs_per_class, "runs per class", AtLeast(2));
//   a.Section("density", "density estimates", [&](auto& d) { DescribeDensity(d, c.density); });
//
// The same list is walked by three archives (in the manner of Drake's Serialize(Archive*)):
//   - ConfigReader parses JSON strictly (unknown keys, wrong types, values out of bounds are
//     InputErrors naming the file and the JSON pointer) over the struct's defaults;
//   - ConfigWriter writes the struct back as JSON (the resolved config: every key, the value used);
//   - ConfigLister lists every key with its default and meaning (the tables of docs/configs.md).
// A branch that only some configs take (a mode's own keys) is guarded by `if (a.Branch(cond))`,
// which the lister always enters so that the docs show every key.

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/json_config.hpp"
#include "repmon/sim/arm_dynamics.hpp"
#include "repmon/sim/task.hpp"

namespace repmon::experiments {

/// A check on a number (or on each number of a list) and, for lists, on their length.
struct Bound {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = false;
  bool high_open = false;
  std::size_t min_count = 0;  ///< lists: at least this many values
  std::string message;        ///< what the error says, e.g. "expected a value > 0"

  bool Holds(double value) const {
    return (low_open ? value > low : value >= low) && (high_open ? value < high : value <= high);
  }
  bool IsEmpty() const { return message.empty(); }
  /// The allowed values in a few symbols, for the docs: "≥ 2", "> 0", "[0, 1]", "(0, 1)", with
  /// "≥ N values" for lists; empty without a bound.
  std::string Text() const;
};

/// value >= low, e.g. AtLeast(2) for counts.
Bound AtLeast(double low, std::string message = "");
/// value > 0.
Bound Positive();
/// value >= 0 (for lists: "expected values >= 0").
Bound NonNegative(bool list = false);
/// low <= value <= high (`message` replaces the default text).
Bound Within(double low, double high, std::string message = "");
/// 0 < value < 1.
Bound Probability();
/// For lists: at least `count` values, each satisfying `each`.
Bound ListOf(std::size_t count, Bound each = {});

/// How a field kept as text in the config (an enumeration, a bandwidth rule) is read and written.
template <typename T>
struct TextCodec {
  std::function<T(const std::string&)> parse;  ///< throws InputError for bad text
  std::function<std::string(const T&)> format;
};

/// A codec for an enumeration from its names; the error lists them ("expected a, b or c").
template <typename E>
TextCodec<E> NamedValues(std::vector<std::pair<E, std::string>> names) {
  TextCodec<E> codec;
  codec.parse = [names](const std::string& text) {
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i].second == text) return names[i].first;
      list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i].second;
    }
    throw InputError("expected " + list + ", found '" + text + "'");
  };
  codec.format = [names](const E& value) {
    for (const auto& [e, name] : names) {
      if (e == value) return name;
    }
    throw InternalError("NamedValues: a value without a name");
  };
  return codec;
}

/// A task file named in a config: its path as written (relative to the config's folder) and,
/// once read, the task it holds.
struct TaskFile {
  std::string path;
  sim::Task task;
};

/// Reads a task file (configs/tasks/*.json): parsing and checks as for any config.
sim::Task LoadTask(const std::filesystem::path& path);

// ---- reading --------------------------------------------------------------------------------

/// Parses a config strictly over the struct's defaults. `config_dir` resolves task files.
class ConfigReader {
 public:
  ConfigReader(JsonObject object, std::filesystem::path config_dir)
      : object_(std::move(object)), config_dir_(std::move(config_dir)) {}

  template <typename T>
  void Field(std::string_view key, T& value, std::string_view /*doc*/, const Bound& bound = {}) {
    const std::string k(key);
    // A task file is read even when its key is absent: the default names one.
    if (object_.Has(k) || std::is_same_v<T, TaskFile>) {
      Read(k, value, bound);
    } else {
      object_.Raw(k);  // marks the key as known
    }
  }
  template <typename T>
  void RequiredField(std::string_view key, T& value, std::string_view /*doc*/,
                     const Bound& bound = {}) {
    const std::string k(key);
    if (!object_.Has(k)) object_.Fail(k, "required key is missing");
    Read(k, value, bound);
  }
  template <typename T>
  void OptionalField(std::string_view key, std::optional<T>& value, std::string_view /*doc*/,
                     const Bound& bound = {}) {
    const std::string k(key);
    object_.Raw(k);
    if (!object_.Has(k)) return;
    value.emplace();
    Read(k, *value, bound);
  }
  template <typename T>
  void TextField(std::string_view key, T& value, std::string_view /*doc*/,
                 const TextCodec<T>& codec) {
    const std::string k(key);
    std::string text;
    if (!object_.Has(k)) return void(object_.Raw(k));
    Read(k, text, {});
    try {
      value = codec.parse(text);
    } catch (const InputError& e) {
      object_.Fail(k, e.message());
    }
  }
  /// A nested object; `describe(reader)` reads its fields; `is_valid(&why)` (when given) checks
  /// the whole and fails naming the object.
  template <typename Describe>
  void Section(std::string_view key, std::string_view /*doc*/, Describe&& describe,
               const std::function<bool(std::string*)>& is_valid = {}) {
    ConfigReader child(object_.Object(std::string(key)), config_dir_);
    describe(child);
    child.Finish(is_valid);
  }
  /// A section of the same form as one listed before (the docs list its keys once).
  template <typename Describe>
  void SectionLike(std::string_view key, std::string_view doc, Describe&& describe) {
    Section(key, doc, std::forward<Describe>(describe));
  }
  /// An object that may be absent; when present, read over `defaults`.
  template <typename T, typename Describe>
  void OptionalSection(std::string_view key, std::optional<T>& value, std::string_view /*doc*/,
                       Describe&& describe, const T& defaults = T{}) {
    const std::string k(key);
    if (!object_.Has(k)) return void(object_.Raw(k));
    value.emplace(defaults);
    ConfigReader child(object_.Object(k), config_dir_);
    describe(child, *value);
    child.Finish({});
  }
  /// A list of objects; element i is read over value[i] when the default list has one, else over
  /// a default T. Absent: the default list stays.
  template <typename T, typename Describe>
  void List(std::string_view key, std::vector<T>& value, std::string_view /*doc*/,
            Describe&& describe, std::size_t min_count = 0, std::size_t max_count = SIZE_MAX) {
    const std::string k(key);
    std::vector<JsonObject> items = object_.ObjectArray(k);
    if (!object_.Has(k)) return;
    if (items.size() < min_count || items.size() > max_count)
      object_.Fail(k, CountMessage(min_count, max_count));
    value.resize(items.size());
    for (std::size_t i = 0; i < items.size(); ++i) {
      ConfigReader child(std::move(items[i]), config_dir_);
      describe(child, value[i]);
      child.Finish({});
    }
  }
  /// A cross-field check: fails naming `key` when `ok` is false.
  void Check(bool ok, std::string_view key, const std::string& message) {
    if (!ok) object_.Fail(std::string(key), message);
  }
  bool Branch(bool taken) const { return taken; }
  bool Has(std::string_view key) const { return object_.Has(std::string(key)); }

  /// Rejects unknown keys, then runs `is_valid` (a failure names this object).
  void Finish(const std::function<bool(std::string*)>& is_valid);
  JsonObject& object() { return object_; }

 private:
  static std::string CountMessage(std::size_t min_count, std::size_t max_count);
  void Read(const std::string& key, double& value, const Bound& bound);
  void Read(const std::string& key, long& value, const Bound& bound);
  void Read(const std::string& key, int& value, const Bound& bound);
  void Read(const std::string& key, std::uint64_t& value, const Bound& bound);
  void Read(const std::string& key, bool& value, const Bound& bound);
  void Read(const std::string& key, std::string& value, const Bound& bound);
  void Read(const std::string& key, std::vector<double>& value, const Bound& bound);
  void Read(const std::string& key, sim::Vector2& value, const Bound& bound);
  void Read(const std::string& key, std::array<double, 2>& value, const Bound& bound);
  void Read(const std::string& key, nlohmann::json& value, const Bound& bound);
  void Read(const std::string& key, TaskFile& value, const Bound& bound);
  void Read(const std::string& key, std::vector<TaskFile>& value, const Bound& bound);

  JsonObject object_;
  std::filesystem::path config_dir_;
};

// ---- writing --------------------------------------------------------------------------------

/// Writes a struct as JSON: every field, in the order of its description.
class ConfigWriter {
 public:
  explicit ConfigWriter(nlohmann::ordered_json& out) : out_(out) {
    if (!out_.is_object()) out_ = nlohmann::ordered_json::object();
  }
  template <typename T>
  void Field(std::string_view key, const T& value, std::string_view, const Bound& = {}) {
    out_[std::string(key)] = ToJson(value);
  }
  template <typename T>
  void RequiredField(std::string_view key, const T& value, std::string_view, const Bound& = {}) {
    out_[std::string(key)] = ToJson(value);
  }
  template <typename T>
  void OptionalField(std::string_view key, const std::optional<T>& value, std::string_view,
                     const Bound& = {}) {
    if (value) out_[std::string(key)] = ToJson(*value);
  }
  template <typename T>
  void TextField(std::string_view key, const T& value, std::string_view,
                 const TextCodec<T>& codec) {
    out_[std::string(key)] = codec.format(value);
  }
  template <typename Describe>
  void Section(std::string_view key, std::string_view, Describe&& describe,
               const std::function<bool(std::string*)>& = {}) {
    ConfigWriter child(out_[std::string(key)]);
    describe(child);
  }
  template <typename Describe>
  void SectionLike(std::string_view key, std::string_view doc, Describe&& describe) {
    Section(key, doc, std::forward<Describe>(describe));
  }
  template <typename T, typename Describe>
  void OptionalSection(std::string_view key, std::optional<T>& value, std::string_view,
                       Describe&& describe, const T& = T{}) {
    if (!value) return;
    ConfigWriter child(out_[std::string(key)]);
    describe(child, *value);
  }
  template <typename T, typename Describe>
  void List(std::string_view key, std::vector<T>& value, std::string_view, Describe&& describe,
            std::size_t = 0, std::size_t = SIZE_MAX) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (T& item : value) {
      nlohmann::ordered_json element = nlohmann::ordered_json::object();
      ConfigWriter child(element);
      describe(child, item);
      list.push_back(std::move(element));
    }
    out_[std::string(key)] = std::move(list);
  }
  void Check(bool, std::string_view, const std::string&) {}
  bool Branch(bool taken) const { return taken; }
  bool Has(std::string_view) const { return true; }

 private:
  static nlohmann::ordered_json ToJson(double v) { return v; }
  static nlohmann::ordered_json ToJson(long v) { return v; }
  static nlohmann::ordered_json ToJson(int v) { return v; }
  static nlohmann::ordered_json ToJson(std::uint64_t v) { return v; }
  static nlohmann::ordered_json ToJson(bool v) { return v; }
  static nlohmann::ordered_json ToJson(const std::string& v) { return v; }
  static nlohmann::ordered_json ToJson(const std::vector<double>& v) { return v; }
  static nlohmann::ordered_json ToJson(const sim::Vector2& v) { return {v(0), v(1)}; }
  static nlohmann::ordered_json ToJson(const std::array<double, 2>& v) { return {v[0], v[1]}; }
  static nlohmann::ordered_json ToJson(const nlohmann::json& v) {
    return nlohmann::ordered_json::parse(v.dump());
  }
  static nlohmann::ordered_json ToJson(const TaskFile& v) { return v.path; }
  static nlohmann::ordered_json ToJson(const std::vector<TaskFile>& v) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const auto& t : v) list.push_back(t.path);
    return list;
  }
  nlohmann::ordered_json& out_;
};

// ---- listing (docs) ---------------------------------------------------------------------------

/// One documented key: its path below the listed struct ("controller.sample_rate"), its default
/// as JSON ("required" or "absent" where there is none) and its meaning.
struct ConfigKey {
  std::string key;
  std::string default_value;  ///< JSON text, or words ("required") when `literal` is false
  std::string meaning;
  bool literal = true;
  std::string allowed;  ///< the field's Bound as text (Bound::Text), empty when unchecked
  /// An integer (or list of integers) with no upper bound of its own: a count, which may size
  /// an allocation, so its limit must be checked elsewhere before work (tests list where).
  bool unbounded_count = false;
};

/// Whether a field of type T holds integers (counts, sizes, seeds), alone or in a list.
template <typename T>
constexpr bool kIsIntegerField = std::is_integral_v<T> && !std::is_same_v<T, bool>;
template <typename T>
constexpr bool kIsIntegerField<std::vector<T>> = kIsIntegerField<T>;
template <typename T>
constexpr bool kIsIntegerField<std::optional<T>> = kIsIntegerField<T>;

/// Lists every key of a description with the defaults of a default-made struct.
class ConfigLister {
 public:
  explicit ConfigLister(std::vector<ConfigKey>& keys, std::string prefix = "")
      : keys_(keys), prefix_(std::move(prefix)) {}
  template <typename T>
  void Field(std::string_view key, const T& value, std::string_view doc, const Bound& bound = {}) {
    Add(key, Dump(value), doc, true, bound.Text(), kIsIntegerField<T> && !BoundedAbove(bound));
  }
  template <typename T>
  void RequiredField(std::string_view key, const T&, std::string_view doc,
                     const Bound& bound = {}) {
    Add(key, "required", doc, false, bound.Text(), kIsIntegerField<T> && !BoundedAbove(bound));
  }
  template <typename T>
  void OptionalField(std::string_view key, const std::optional<T>&, std::string_view doc,
                     const Bound& bound = {}) {
    Add(key, "absent", doc, false, bound.Text(), kIsIntegerField<T> && !BoundedAbove(bound));
  }
  template <typename T>
  void TextField(std::string_view key, const T& value, std::string_view doc,
                 const TextCodec<T>& codec) {
    Add(key, nlohmann::json(codec.format(value)).dump(), doc);
  }
  template <typename Describe>
  void Section(std::string_view key, std::string_view doc, Describe&& describe,
               const std::function<bool(std::string*)>& = {}) {
    if (!doc.empty()) Add(key, "", doc);
    ConfigLister child(keys_, prefix_ + std::string(key) + ".");
    describe(child);
  }
  template <typename Describe>
  void SectionLike(std::string_view key, std::string_view doc, Describe&&) {
    Add(key, "", doc);
  }
  template <typename T, typename Describe>
  void OptionalSection(std::string_view key, std::optional<T>&, std::string_view doc,
                       Describe&& describe, const T& defaults = T{}) {
    Add(key, "absent", doc, false);
    T example = defaults;
    ConfigLister child(keys_, prefix_ + std::string(key) + ".");
    describe(child, example);
  }
  template <typename T, typename Describe>
  void List(std::string_view key, std::vector<T>& value, std::string_view doc, Describe&& describe,
            std::size_t = 0, std::size_t = SIZE_MAX) {
    // An empty default list documents its elements' keys once ([i]); a list with default
    // elements (the two joints) documents each, since their defaults differ.
    if (value.empty()) {
      Add(key, "[]", doc);
      T example{};
      ConfigLister child(keys_, prefix_ + std::string(key) + "[i].");
      describe(child, example);
      return;
    }
    Add(key, "", std::string(doc) + " (" + std::to_string(value.size()) + " entries)");
    for (std::size_t i = 0; i < value.size(); ++i) {
      T example = value[i];
      ConfigLister child(keys_, prefix_ + std::string(key) + "[" + std::to_string(i) + "].");
      describe(child, example);
    }
  }
  void Check(bool, std::string_view, const std::string&) {}
  bool Branch(bool) const { return true; }
  bool Has(std::string_view) const { return true; }

 private:
  template <typename T>
  static std::string Dump(const T& value) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    ConfigWriter writer(j);
    writer.Field("v", value, "");
    return j["v"].dump();
  }
  static bool BoundedAbove(const Bound& bound) { return std::isfinite(bound.high); }
  void Add(std::string_view key, std::string default_value, std::string_view doc,
           bool literal = true, std::string allowed = "", bool unbounded_count = false) {
    keys_.push_back({prefix_ + std::string(key), std::move(default_value), std::string(doc),
                     literal, std::move(allowed), unbounded_count});
  }
  std::vector<ConfigKey>& keys_;
  std::string prefix_;
};

// ---- the three uses of a description -----------------------------------------------------

/// Parses `json` (from `source`, task files relative to `config_dir`) into a T over its defaults.
template <typename T, typename Describe>
T ReadConfig(const nlohmann::json& json, const std::string& source,
             const std::filesystem::path& config_dir, Describe&& describe) {
  T value{};
  ConfigReader reader(JsonObject(json, source), config_dir);
  describe(reader, value);
  reader.Finish({});
  return value;
}

/// The resolved config: every field of `value` as JSON.
template <typename T, typename Describe>
nlohmann::ordered_json WriteConfig(T value, Describe&& describe) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  ConfigWriter writer(out);
  describe(writer, value);
  return out;
}

/// Every key of T's description with the defaults of `defaults`.
template <typename T, typename Describe>
std::vector<ConfigKey> ListConfig(T defaults, Describe&& describe) {
  std::vector<ConfigKey> keys;
  ConfigLister lister(keys);
  describe(lister, defaults);
  return keys;
}

/// A markdown table of `keys` (| key | default | meaning |).
std::string KeyTable(std::span<const ConfigKey> keys);

}  // namespace repmon::experiments
