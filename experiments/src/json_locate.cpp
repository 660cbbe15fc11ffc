#include "repmon/experiments/json_locate.hpp"

#include <algorithm>
#include <functional>
#include <set>
#include <string_view>
#include <utility>

#include "repmon/experiments/json_config.hpp"

namespace repmon::experiments {

namespace {

/// A pointer's reference token for `key`: '~' and '/' escaped as RFC 6901 says.
std::string EscapeToken(const std::string& key) {
  std::string out;
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

/// Walks JSON text and tells `visit` the pointer and byte of every value as it is met (a member
/// by its key's opening quote); `visit` returns false to stop. Text that breaks off or does not
/// parse ends the walk where it breaks (the text of a refusal's place is normally valid JSON).
class Walker {
 public:
  using Visit = std::function<bool(const std::string& pointer, std::size_t at)>;
  Walker(const std::string& text, Visit visit) : text_(text), visit_(std::move(visit)) {}

  void Run() {
    SkipSpace();
    if (visit_("", at_)) Value("", 0);
  }

 private:
  /// False when the walk stops: the visitor said so, or the text ended or broke.
  bool Value(const std::string& pointer, int depth) {
    SkipSpace();
    if (at_ >= text_.size() || depth > kMaxJsonDepth) return false;
    if (text_[at_] == '{') return Object(pointer, depth);
    if (text_[at_] == '[') return Array(pointer, depth);
    if (text_[at_] == '"') {
      std::string ignored;
      return String(ignored);
    }
    // A number, true, false or null: up to the next delimiter.
    while (at_ < text_.size() && std::string_view(",]} \t\r\n").find(text_[at_]) == npos) ++at_;
    return true;
  }

  bool Object(const std::string& pointer, int depth) {
    ++at_;
    if (Closes('}')) return true;
    while (true) {
      SkipSpace();
      const std::size_t key_at = at_;
      std::string key;
      if (!Is('"') || !String(key)) return false;
      const std::string member = pointer + "/" + EscapeToken(key);
      if (!visit_(member, key_at)) return false;
      SkipSpace();
      if (!Is(':')) return false;
      ++at_;
      if (!Value(member, depth + 1)) return false;
      if (!Continues('}')) return !broken_;
    }
  }

  bool Array(const std::string& pointer, int depth) {
    ++at_;
    if (Closes(']')) return true;
    for (long index = 0;; ++index) {
      SkipSpace();
      const std::string element = pointer + "/" + std::to_string(index);
      if (!visit_(element, at_) || !Value(element, depth + 1)) return false;
      if (!Continues(']')) return !broken_;
    }
  }

  /// Reads a string from its opening quote into `out` (escapes decoded but for \u, kept as
  /// written: keys of configs are plain ASCII names).
  bool String(std::string& out) {
    ++at_;
    while (at_ < text_.size()) {
      const char c = text_[at_++];
      if (c == '"') return true;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (at_ >= text_.size()) return false;
      const char e = text_[at_++];
      static constexpr std::string_view kFrom = "bfnrt", kTo = "\b\f\n\r\t";
      if (e == 'u') {
        out += "\\u";
      } else if (const auto k = kFrom.find(e); k != npos) {
        out += kTo[k];
      } else {
        out += e;  // \" \\ \/
      }
    }
    return false;
  }

  /// After a member or element: true at a comma (another follows); false at `close` (consumed)
  /// or at anything else (broken_ set).
  bool Continues(char close) {
    SkipSpace();
    if (Is(',')) {
      ++at_;
      return true;
    }
    broken_ = !Is(close);
    if (!broken_) ++at_;
    return false;
  }

  /// Whether the object or array just opened closes at once (consumed).
  bool Closes(char close) {
    SkipSpace();
    if (!Is(close)) return false;
    ++at_;
    return true;
  }

  bool Is(char c) const { return at_ < text_.size() && text_[at_] == c; }
  void SkipSpace() {
    while (at_ < text_.size() && std::string_view(" \t\r\n").find(text_[at_]) != npos) ++at_;
  }

  static constexpr std::size_t npos = std::string_view::npos;
  const std::string& text_;
  Visit visit_;
  std::size_t at_ = 0;
  bool broken_ = false;
};

}  // namespace

std::optional<std::size_t> FindPointer(const std::string& text, const std::string& pointer) {
  std::optional<std::size_t> found;
  Walker(text, [&](const std::string& at_pointer, std::size_t at) {
    if (at_pointer == pointer) found = at;
    return !found;
  }).Run();
  return found;
}

std::optional<std::size_t> FindDuplicateKey(const std::string& text) {
  // Every value has a pointer of its own, so a member's pointer met twice is a key written twice
  // in one object.
  std::set<std::string> seen;
  std::optional<std::size_t> found;
  Walker(text, [&](const std::string& pointer, std::size_t at) {
    if (!seen.insert(pointer).second) found = at;
    return !found;
  }).Run();
  return found;
}

ErrorPlace PlaceOfByte(const std::string& file, const std::string& text, std::size_t at) {
  at = std::min(at, text.size());
  ErrorPlace place = ErrorPlace::File(file);
  place.line =
      1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const std::size_t line_start = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  place.column = static_cast<long>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return place;
}

InputError WithLineOfPointer(const InputError& error, const std::string& file,
                             const std::string& text) {
  const ErrorPlace& where = error.where();
  if (where.file != file || where.line > 0 || where.pointer.empty()) return error;
  // A refusal of several keys lists them "/a, /b"; the root is "/" in messages.
  for (std::size_t from = 0; from < where.pointer.size();) {
    const std::size_t end = std::min(where.pointer.find(", ", from), where.pointer.size());
    const std::string one = where.pointer.substr(from, end - from);
    if (const auto at = FindPointer(text, one == "/" ? "" : one)) {
      ErrorPlace place = PlaceOfByte(file, text, *at);
      place.pointer = where.pointer;
      place.parameter = where.parameter;
      return InputError(error.message(), std::move(place));
    }
    from = end + 2;
  }
  return error;
}

}  // namespace repmon::experiments
