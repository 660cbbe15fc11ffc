#pragma once
// Strict reading of JSON configs: every key is looked up through a JsonObject, which remembers
// what was read, so that an unknown key, a wrong type or a value out of range becomes one
// InputError naming the file and the JSON path (e.g. "study.json: /plant/friction/coulomb: ...").

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/json_locate.hpp"

namespace repmon::experiments {

/// The deepest nesting of objects and arrays a config may have.
inline constexpr int kMaxJsonDepth = 64;

/// Parses a whole file (a regular file of at most kMaxConfigFileBytes): syntax errors name the
/// file, line and column; nesting deeper than kMaxJsonDepth and a key given twice in one object
/// are errors too.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);
/// The same checks on text already read; `source` names it in messages.
nlohmann::json ParseJsonText(const std::string& text, const std::string& source);
/// The text of a JSON file: a regular file of at most kMaxConfigFileBytes, not blank.
std::string ReadJsonText(const std::filesystem::path& path);

/// `use` applied to the JSON of `path` (read as ReadJsonFile reads it). A refusal from `use` that
/// names a key of this file by its JSON pointer gains the line and column the key is written at.
template <typename Use>
auto UseJsonFile(const std::filesystem::path& path, Use&& use) {
  const std::string text = ReadJsonText(path);
  const nlohmann::json json = ParseJsonText(text, path.string());
  try {
    return use(json);
  } catch (const InputError& e) {
    throw WithLineOfPointer(e, path.string(), text);
  }
}

class JsonObject {
 public:
  /// `value` must be an object; `source` names the file, `path` is the JSON pointer to it.
  JsonObject(const nlohmann::json& value, std::string source, std::string path = "");

  bool Has(const std::string& key) const;
  /// Number at `key`, or `fallback` when absent. Checks the type and finiteness.
  double Number(const std::string& key, double fallback);
  long Integer(const std::string& key, long fallback);
  /// A seed: an integer in [0, 2^64).
  std::uint64_t Seed(const std::string& key, std::uint64_t fallback);
  bool Boolean(const std::string& key, bool fallback);
  std::string String(const std::string& key, const std::string& fallback);
  /// Array of exactly `size` numbers (size 0: any length).
  std::vector<double> NumberArray(const std::string& key, const std::vector<double>& fallback,
                                  std::size_t size = 0);
  /// Sub-object at `key`; absent: an empty object.
  JsonObject Object(const std::string& key);
  /// Array of objects at `key`; absent: none.
  std::vector<JsonObject> ObjectArray(const std::string& key);
  /// The raw value at `key` (marks it read), or null when absent.
  const nlohmann::json& Raw(const std::string& key);

  /// Throws for the first key that was never read.
  void RejectUnknownKeys() const;
  /// An InputError naming this object's file and the path of `key`.
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  const std::string& source() const { return source_; }
  /// The JSON pointer of `key` in this object; of the object itself for an empty key.
  std::string PathOf(const std::string& key) const {
    if (key.empty()) return path_.empty() ? "/" : path_;
    return path_ + "/" + key;
  }

 private:
  const nlohmann::json* Find(const std::string& key);
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
  std::set<std::string> read_;
};

/// Whether `value` is an integer in [0, 2^64), i.e. a valid seed.
bool IsSeedValue(const nlohmann::json& value);

/// What a JSON value is, for messages: its type, and a number or string itself.
std::string JsonTypeName(const nlohmann::json& value);

}  // namespace repmon::experiments
