#include "repmon/experiments/json_config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/json_locate.hpp"

namespace repmon::experiments {

namespace {

// Finds where the parser stopped, for the errors nlohmann's DOM parser reports without a place
// (a number too large for a double): a second parse, by events, that keeps nothing but the
// position of the first error.
class ErrorLocator final : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::size_t position = 0;
  std::size_t token_length = 0;

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t at, const std::string& last_token,
                   const nlohmann::detail::exception&) override {
    position = at;
    token_length = last_token.size();
    return false;
  }
};

// The place of the token at which parsing `text` fails (the file alone if it does not fail).
ErrorPlace PlaceOfParseFailure(const std::string& file, const std::string& text) {
  ErrorLocator locator;
  if (nlohmann::json::sax_parse(text, &locator)) return ErrorPlace::File(file);
  // `position` counts the bytes read, the failing token's included.
  return PlaceOfByte(file, text,
                     locator.position - std::min(locator.position, locator.token_length));
}

/// The byte that opens the first array or object nested deeper than `max_depth` (brackets
/// inside strings do not count), or the text's end when none does.
std::size_t FirstTooDeep(const std::string& text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\') {
        ++k;  // the escaped character
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return k;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return text.size();
}

}  // namespace

// Nesting is bounded because deeper input would exhaust the stack of whoever walks it; a key
// twice in one object is an error because nlohmann would keep the last silently.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file) {
  std::vector<std::set<std::string>> keys;  // one set per open object
  std::string duplicate;
  const nlohmann::json::parser_callback_t check =
      [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (depth > kMaxJsonDepth) {
          throw InputError("nested more than " + std::to_string(kMaxJsonDepth) +
                               " levels deep (kMaxJsonDepth, docs/limits.md)",
                           PlaceOfByte(file, text, FirstTooDeep(text, kMaxJsonDepth)));
        }
        if (event == Event::object_start) keys.emplace_back();
        if (event == Event::object_end && !keys.empty()) keys.pop_back();
        if (event == Event::key && !keys.empty() &&
            !keys.back().insert(parsed.get<std::string>()).second) {
          const std::optional<std::size_t> second = FindDuplicateKey(text);
          throw InputError(
              "key '" + EchoText(parsed.get<std::string>()) + "' appears twice in one object",
              second ? PlaceOfByte(file, text, *second) : ErrorPlace::File(file));
        }
        return true;
      };
  try {
    return nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann counts the byte after the offending one.
    std::string what = e.what();
    const auto detail = what.find("syntax error");
    throw InputError(
        detail == std::string::npos ? "invalid JSON" : "invalid JSON: " + what.substr(detail),
        PlaceOfByte(file, text, e.byte > 0 ? e.byte - 1 : 0));
  } catch (const nlohmann::json::exception& e) {
    // Strip nlohmann's "[json.exception.out_of_range.406] " prefix.
    const std::string what = e.what();
    const auto close = what.find("] ");
    throw InputError(
        "invalid JSON: " + (close == std::string::npos ? what : what.substr(close + 2)),
        PlaceOfParseFailure(file, text));
  }
}

std::string ReadJsonText(const std::filesystem::path& path) {
  std::string text = ReadInputFile(path, kMaxConfigFileBytes);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError("the file is empty", ErrorPlace::File(path.string()));
  }
  return text;
}

nlohmann::json ReadJsonFile(const std::filesystem::path& path) {
  return ParseJsonText(ReadJsonText(path), path.string());
}

bool IsSeedValue(const nlohmann::json& value) {
  // nlohmann-json keeps integers that fit in int64 as signed, larger ones as unsigned.
  return value.is_number_unsigned() || (value.is_number_integer() && value.get<long>() >= 0);
}

std::string JsonTypeName(const nlohmann::json& value) {
  if (value.is_number()) return "the number " + value.dump();
  if (value.is_string()) return "a string '" + EchoText(value.get<std::string>()) + "'";
  if (value.is_boolean()) return "a boolean";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

JsonObject::JsonObject(const nlohmann::json& value, std::string source, std::string path)
    : value_(&value), source_(std::move(source)), path_(std::move(path)) {
  if (!value.is_object()) {
    throw InputError("expected an object, found " + JsonTypeName(value),
                     ErrorPlace::Pointer(source_, path_.empty() ? "/" : path_));
  }
}

void JsonObject::Fail(const std::string& key, const std::string& message) const {
  throw InputError(message, ErrorPlace::Pointer(source_, PathOf(key)));
}

const nlohmann::json* JsonObject::Find(const std::string& key) {
  read_.insert(key);
  const auto it = value_->find(key);
  return it == value_->end() ? nullptr : &*it;
}

bool JsonObject::Has(const std::string& key) const {
  return value_->contains(key);
}

double JsonObject::Number(const std::string& key, double fallback) {
  const nlohmann::json* v = Find(key);
  double number = fallback;
  if (v != nullptr) {
    if (!v->is_number()) Fail(key, "expected a number, found " + JsonTypeName(*v));
    number = v->get<double>();
    if (!std::isfinite(number)) Fail(key, "expected a finite number");
  }
  return number;
}

long JsonObject::Integer(const std::string& key, long fallback) {
  const nlohmann::json* v = Find(key);
  long number = fallback;
  if (v != nullptr) {
    if (!v->is_number_integer()) Fail(key, "expected an integer, found " + JsonTypeName(*v));
    // nlohmann keeps integers above the signed range as unsigned; get<long> would wrap them.
    if (v->is_number_unsigned() &&
        v->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<long>::max())) {
      Fail(key, "expected an integer up to " + std::to_string(std::numeric_limits<long>::max()) +
                    ", found " + v->dump());
    }
    number = v->get<long>();
  }
  return number;
}

std::uint64_t JsonObject::Seed(const std::string& key, std::uint64_t fallback) {
  const nlohmann::json* v = Find(key);
  std::uint64_t seed = fallback;
  if (v != nullptr) {
    if (!IsSeedValue(*v)) Fail(key, "expected an integer in [0, 2^64), found " + JsonTypeName(*v));
    seed = v->get<std::uint64_t>();
  }
  return seed;
}

bool JsonObject::Boolean(const std::string& key, bool fallback) {
  const nlohmann::json* v = Find(key);
  bool flag = fallback;
  if (v != nullptr) {
    if (!v->is_boolean()) Fail(key, "expected true or false, found " + JsonTypeName(*v));
    flag = v->get<bool>();
  }
  return flag;
}

std::string JsonObject::String(const std::string& key, const std::string& fallback) {
  const nlohmann::json* v = Find(key);
  std::string text = fallback;
  if (v != nullptr) {
    if (!v->is_string()) Fail(key, "expected a string, found " + JsonTypeName(*v));
    text = v->get<std::string>();
  }
  return text;
}

std::vector<double> JsonObject::NumberArray(const std::string& key,
                                            const std::vector<double>& fallback, std::size_t size) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return fallback;
  if (!v->is_array()) Fail(key, "expected an array of numbers, found " + JsonTypeName(*v));
  if (size != 0 && v->size() != size) {
    Fail(key, "expected " + std::to_string(size) + " numbers, found " + std::to_string(v->size()));
  }
  std::vector<double> numbers;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto& item = (*v)[i];
    if (!item.is_number() || !std::isfinite(item.get<double>())) {
      Fail(key + "/" + std::to_string(i), "expected a finite number, found " + JsonTypeName(item));
    }
    numbers.push_back(item.get<double>());
  }
  return numbers;
}

JsonObject JsonObject::Object(const std::string& key) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return JsonObject(kEmpty, source_, PathOf(key));
  if (!v->is_object()) Fail(key, "expected an object, found " + JsonTypeName(*v));
  return JsonObject(*v, source_, PathOf(key));
}

std::vector<JsonObject> JsonObject::ObjectArray(const std::string& key) {
  const nlohmann::json* v = Find(key);
  std::vector<JsonObject> objects;
  if (v == nullptr) return objects;
  if (!v->is_array()) Fail(key, "expected an array of objects, found " + JsonTypeName(*v));
  for (std::size_t i = 0; i < v->size(); ++i) {
    objects.emplace_back((*v)[i], source_, PathOf(key) + "/" + std::to_string(i));
  }
  return objects;
}

const nlohmann::json& JsonObject::Raw(const std::string& key) {
  static const nlohmann::json kNull;
  const nlohmann::json* v = Find(key);
  return v == nullptr ? kNull : *v;
}

void JsonObject::RejectUnknownKeys() const {
  for (const auto& [key, value] : value_->items()) {
    if (read_.count(key) == 0) Fail(EchoText(key), "unknown key");  // a 10 MB key is cut
  }
}

}  // namespace repmon::experiments
