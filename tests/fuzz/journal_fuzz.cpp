// The sweep journal on arbitrary bytes: reading it (checksums, torn tails, damage in the middle)
// and each record it keeps as a case record, as resuming does.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzz_support.hpp"
#include "repmon/experiments/case_journal.hpp"
#include "repmon/experiments/case_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace repmon::experiments;
  const auto path = std::filesystem::temp_directory_path() /
                    ("repmon_journal_fuzz_" + std::to_string(::getpid()));
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  repmon::fuzz::ExpectOnlyInputErrors([&] {
    CaseJournal journal(path);
    for (const std::string& payload : journal.TakeRecords()) {
      const auto json = nlohmann::ordered_json::parse(payload, nullptr, false);
      if (json.is_discarded()) continue;
      repmon::fuzz::ExpectOnlyInputErrors([&] { json.get<CaseRecord>(); });
    }
  });
  std::filesystem::remove(path);
  return 0;
}
