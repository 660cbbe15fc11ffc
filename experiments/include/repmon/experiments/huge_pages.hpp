#pragma once
// Large column buffers backed by huge pages. A column of 1.3 million doubles is 2,600 pages of
// 4 KiB, each faulted in on first touch; on a virtual machine a fault costs microseconds, and the
// faults of a log's columns cost more than reading them (measured: docs/performance.md). Linux's
// transparent huge pages in their default "madvise" mode back a region with 2 MiB pages once it
// is advised so, before it is touched.

#include <cstddef>
#include <vector>

namespace repmon::experiments {

/// Below this a buffer is left to the allocator as it is (a huge page would be mostly empty).
inline constexpr std::size_t kHugePageAdviceBytes = std::size_t{4} << 20;

/// A hint to back the whole pages of [data, data + bytes) with huge pages; nothing where the
/// system has none, where the buffer is small, or where the kernel declines.
void AdviseHugePages(const void* data, std::size_t bytes);

/// `values.reserve(count)`, the reserved buffer advised for huge pages.
template <typename T>
void ReserveLarge(std::vector<T>& values, std::size_t count) {
  values.reserve(count);
  AdviseHugePages(values.data(), values.capacity() * sizeof(T));
}

}  // namespace repmon::experiments
