#pragma once
// repmon's one error family. Every error a library function throws on purpose is a repmon::Error
// of one kind, carrying its message and where the fault lies (file, line, column, JSON pointer,
// parameter or flag name). The message never repeats the place: what() composes both, in the
// order "file:line:column: /pointer: parameter: message", so a caller that knows more of the
// place (the file a sample set came from, say) adds it with In() instead of rebuilding the text.

#include <stdexcept>
#include <string>
#include <utility>

namespace repmon {

enum class ErrorKind {
  kBadInput,       ///< the user's config, data, flag or argument is at fault
  kSolverFailure,  ///< a numerical solver (CVODE, Ceres) failed on valid input
  kInterrupted,    ///< SIGINT/SIGTERM stopped the work; finished work is kept
  kIo,             ///< reading or writing a file failed (disk full, permissions)
  kInternal,       ///< a broken invariant: a bug in repmon
};

/// Where an error lies; empty fields are unknown. Lines and columns are 1-based, 0 when unknown.
struct ErrorPlace {
  std::string file;
  long line = 0;
  long column = 0;
  std::string pointer;    ///< JSON pointer into a config, e.g. "/density/grid_size"
  std::string parameter;  ///< a parameter or flag name, e.g. "grid_size" or "--grid-size"

  static ErrorPlace File(std::string file) { return {std::move(file), 0, 0, {}, {}}; }
  static ErrorPlace Parameter(std::string name) { return {{}, 0, 0, {}, std::move(name)}; }
  static ErrorPlace Pointer(std::string file, std::string pointer) {
    return {std::move(file), 0, 0, std::move(pointer), {}};
  }

  /// "file:line:column: /pointer: parameter: " (the parts known), or "".
  std::string Prefix() const {
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `text += ":" + number`.
    std::string text = file;
    if (!file.empty() && line > 0) text.append(":").append(std::to_string(line));
    if (!file.empty() && line > 0 && column > 0) text.append(":").append(std::to_string(column));
    for (const std::string* part : {&pointer, &parameter}) {
      if (part->empty()) continue;
      if (!text.empty()) text.append(": ");
      text.append(*part);
    }
    if (!text.empty()) text.append(": ");
    return text;
  }
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string message, ErrorPlace where = {})
      : std::runtime_error(where.Prefix() + message),
        kind_(kind),
        message_(std::move(message)),
        where_(std::move(where)) {}

  ErrorKind kind() const { return kind_; }
  /// The message without the place.
  const std::string& message() const { return message_; }
  const ErrorPlace& where() const { return where_; }

  /// A copy with the unknown parts of the place filled in from `outer` (what is known stays).
  template <typename Self>
  static Self Placed(const Self& error, const ErrorPlace& outer) {
    ErrorPlace place = error.where();
    if (place.file.empty()) {
      place.file = outer.file;
      place.line = outer.line;
      place.column = outer.column;
    }
    if (place.pointer.empty()) place.pointer = outer.pointer;
    if (place.parameter.empty()) place.parameter = outer.parameter;
    return Self(error.message(), std::move(place));
  }

 private:
  ErrorKind kind_;
  std::string message_;
  ErrorPlace where_;
};

/// The user's input is at fault. The `repmon` program exits with code 2.
class InputError : public Error {
 public:
  explicit InputError(std::string message, ErrorPlace where = {})
      : Error(ErrorKind::kBadInput, std::move(message), std::move(where)) {}
  InputError In(const ErrorPlace& outer) const { return Placed(*this, outer); }
};

/// A solver failed on input that passed every check (CVODE's step limit, a Ceres fit that did
/// not converge). Exit code 4.
class SolverError : public Error {
 public:
  explicit SolverError(std::string message, ErrorPlace where = {})
      : Error(ErrorKind::kSolverFailure, std::move(message), std::move(where)) {}
  SolverError In(const ErrorPlace& outer) const { return Placed(*this, outer); }
};

/// SIGINT or SIGTERM stopped the run. Exit code 128 + the signal.
class Interrupted : public Error {
 public:
  explicit Interrupted(std::string message, ErrorPlace where = {})
      : Error(ErrorKind::kInterrupted, std::move(message), std::move(where)) {}
};

/// Reading or writing a file failed for a reason outside the input's content. Exit code 5.
class IoError : public Error {
 public:
  explicit IoError(std::string message, ErrorPlace where = {})
      : Error(ErrorKind::kIo, std::move(message), std::move(where)) {}
};

/// A broken invariant inside repmon (a bug, never the user's fault). Exit code 1.
class InternalError : public Error {
 public:
  explicit InternalError(std::string message, ErrorPlace where = {})
      : Error(ErrorKind::kInternal, std::move(message), std::move(where)) {}
};

}  // namespace repmon
