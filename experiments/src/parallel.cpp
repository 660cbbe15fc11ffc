#include "repmon/experiments/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace repmon::experiments {

int DefaultThreadCount() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void ParallelFor(long count, int threads, const std::function<void(long)>& job,
                 const std::function<void(long)>& on_done) {
  std::atomic<long> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr error;
  long finished = 0;
  auto worker = [&]() {
    while (!failed.load()) {
      const long i = next.fetch_add(1);
      if (i >= count) return;
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++finished;
      if (on_done) on_done(finished);
    }
  };
  const int helpers = std::max(0, std::min<int>(threads, static_cast<int>(count)) - 1);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(helpers));
  for (int t = 0; t < helpers; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

std::vector<std::vector<long>> GroupByKey(long count, const std::function<std::size_t(long)>& key,
                                          const std::function<int(std::size_t)>& width) {
  std::vector<std::vector<long>> groups;
  std::map<std::size_t, std::size_t> open;  // key -> its group that still has room
  for (long i = 0; i < count; ++i) {
    const std::size_t k = key(i);
    const auto found = open.find(k);
    if (found == open.end() ||
        groups[found->second].size() >= static_cast<std::size_t>(std::max(width(k), 1))) {
      open[k] = groups.size();
      groups.emplace_back();
    }
    groups[open[k]].push_back(i);
  }
  return groups;
}

}  // namespace repmon::experiments
