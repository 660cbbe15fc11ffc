// Reading one log in each form repmon reads, as `repmon monitor` reads it (three columns of the
// 1.3 M-row, 16-column log of tests/bench/monitor_large_log.sh), without the monitoring: the
// reader's own cost. Run that script first; this reads its WORK_DIR from REPMON_READ_BENCH_DIR
// (a form whose file is missing there is skipped with a message).
// Usage: REPMON_READ_BENCH_DIR=/tmp/mlog build/tests/bench/bench_read_log

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "repmon/experiments/table_input.hpp"

namespace {

void ReadLog(benchmark::State& state, const std::string& name) {
  const char* dir = std::getenv("REPMON_READ_BENCH_DIR");
  if (dir == nullptr) {
    state.SkipWithError("set REPMON_READ_BENCH_DIR to monitor_large_log.sh's WORK_DIR");
    return;
  }
  const std::string location = std::string(dir) + "/" + name;
  const std::string path = location.substr(0, location.find(":/"));
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("no " + path).c_str());
    return;
  }
  const repmon::experiments::CsvReadOptions options{{"cycle", "ch0", "ch1"},
                                                    repmon::experiments::CsvDelimiter::kAuto};
  for (auto _ : state) {
    const auto table = repmon::experiments::ReadTable(location, options);
    benchmark::DoNotOptimize(table.NumericColumn(table.ColumnIndex("ch0")).sum());
  }
}

BENCHMARK_CAPTURE(ReadLog, csv, std::string("large_log.csv"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, gzip, std::string("large_log.csv.gz"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, zstd, std::string("large_log.csv.zst"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, hdf5, std::string("large_log.h5:/log"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReadLog, npy, std::string("large_log_npy"))->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
