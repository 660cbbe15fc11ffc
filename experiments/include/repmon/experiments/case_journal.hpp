#pragma once
// The durable record of finished sweep cases: an append-only text file, one record per line,
// "<payload>\t<checksum>\n". Each record is written with one write(2) as its case finishes, so
// it survives the process being killed; the file is fdatasync'ed at most once a second, bounding
// what a machine crash can lose. On opening, a torn or garbled last record (the process died
// mid-write) is detected by its missing newline or checksum and cut off; damage anywhere else is
// an error, since it cannot come from an interrupted append.

#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace repmon::experiments {

class CaseJournal {
 public:
  /// Opens `path`, creating it when absent, and loads its valid records.
  explicit CaseJournal(std::filesystem::path path);
  ~CaseJournal();
  CaseJournal(const CaseJournal&) = delete;
  CaseJournal& operator=(const CaseJournal&) = delete;

  /// Payloads found when the journal was opened, in file order.
  const std::vector<std::string>& records() const { return records_; }
  /// The same, handed over (the journal keeps none afterwards), to hold them only once.
  std::vector<std::string> TakeRecords() {
    std::vector<std::string> taken;
    taken.swap(records_);
    return taken;
  }
  /// Bytes of a torn last record that were cut off when opening (0 when none).
  std::size_t discarded_bytes() const { return discarded_bytes_; }

  /// Appends one record; `payload` must not contain a newline or a tab. Thread-safe.
  void Append(const std::string& payload);

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<std::string> records_;
  std::size_t discarded_bytes_ = 0;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_sync_;
};

/// 64-bit FNV-1a of `text`, as 16 hex digits (the journal's record checksum).
std::string JournalChecksum(const std::string& text);

}  // namespace repmon::experiments
