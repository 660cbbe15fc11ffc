#pragma once
// Places in the text of a JSON file: where a JSON pointer's key is written, where a key appears
// a second time in one object. A config is checked on its parsed value, which keeps no
// positions; these find the line and column again for a refusal, from the text it was read from.

#include <cstddef>
#include <optional>
#include <string>

#include "repmon/error.hpp"

namespace repmon::experiments {

/// The byte of `text` at which the value that JSON pointer `pointer` names is written: the
/// opening quote of its key for an object member, the value itself for an array element or the
/// root. nullopt when the text has no such value or does not parse that far.
std::optional<std::size_t> FindPointer(const std::string& text, const std::string& pointer);

/// The opening quote of the first key that appears a second time in one object, or nullopt.
std::optional<std::size_t> FindDuplicateKey(const std::string& text);

/// The line and column (1-based) of byte `at` of `text`, in a place naming `file`.
ErrorPlace PlaceOfByte(const std::string& file, const std::string& text, std::size_t at);

/// `error` with the line and column of its pointer's key in `text`, the text of `file`, when it
/// names that file without a line and its pointer (or the first of a list "/a, /b" that the text
/// has) is written there; otherwise `error` unchanged.
InputError WithLineOfPointer(const InputError& error, const std::string& file,
                             const std::string& text);

}  // namespace repmon::experiments
