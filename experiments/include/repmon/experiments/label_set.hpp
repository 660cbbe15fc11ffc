#pragma once
// The labels seen so far, exactly and compactly: 12 to 20 bytes a label beyond its text, where
// a std::set<std::string> takes some 80. Monitoring a long log in blocks checks each new
// execution's label against every earlier one of its stream (rows of one execution must be
// contiguous), and a year of one-a-minute executions is half a million labels.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace repmon::experiments {

class LabelSet {
 public:
  /// Adds `label`; false when it was there already. InputError beyond 2^32 - 1 labels or 4 GiB
  /// of their text.
  bool Insert(std::string_view label);
  std::size_t size() const { return ends_.size(); }

 private:
  std::string_view Label(std::uint32_t index) const;
  /// The slot of `label`: where it is, or the empty slot where it goes.
  std::size_t Find(std::string_view label, std::size_t hash) const;
  void Grow();

  std::string text_;                 ///< every label, end to end
  std::vector<std::uint32_t> ends_;  ///< where each label's text ends
  /// Open addressing with linear probing: label index + 1, 0 for an empty slot; at most half
  /// full.
  std::vector<std::uint32_t> slots_;
};

}  // namespace repmon::experiments
