#include "repmon/experiments/label_set.hpp"

#include <functional>

#include "repmon/error.hpp"

namespace repmon::experiments {

std::string_view LabelSet::Label(std::uint32_t index) const {
  const std::uint32_t begin = index == 0 ? 0 : ends_[index - 1];
  return std::string_view(text_).substr(begin, ends_[index] - begin);
}

std::size_t LabelSet::Find(std::string_view label, std::size_t hash) const {
  const std::size_t mask = slots_.size() - 1;  // a power of two
  for (std::size_t slot = hash & mask;; slot = (slot + 1) & mask) {
    if (slots_[slot] == 0 || Label(slots_[slot] - 1) == label) return slot;
  }
}

void LabelSet::Grow() {
  std::vector<std::uint32_t> old = std::move(slots_);
  slots_.assign(old.empty() ? 64 : 2 * old.size(), 0);
  for (const std::uint32_t entry : old) {
    if (entry == 0) continue;
    const std::string_view label = Label(entry - 1);
    slots_[Find(label, std::hash<std::string_view>{}(label))] = entry;
  }
}

bool LabelSet::Insert(std::string_view label) {
  if (2 * (ends_.size() + 1) > slots_.size()) Grow();
  const std::size_t slot = Find(label, std::hash<std::string_view>{}(label));
  if (slots_[slot] != 0) return false;
  if (ends_.size() >= UINT32_MAX - 1 || text_.size() + label.size() > UINT32_MAX) {
    throw InputError("more than 2^32 execution labels, or 4 GiB of them, in one stream");
  }
  text_.append(label);
  ends_.push_back(static_cast<std::uint32_t>(text_.size()));
  slots_[slot] = static_cast<std::uint32_t>(ends_.size());
  return true;
}

}  // namespace repmon::experiments
