// The child process of ReadIsolated and the pipe that brings its columns back: a tagged sequence
// of whole columns (a name, a numeric flag, its numbers and its texts) and streamed numeric
// columns (a name, the elements' kind, their count, then the elements), ended by a done tag or by
// an InputError (message and place); every length is checked against the limits before it
// allocates.

#include "repmon/experiments/isolated_read.hpp"

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>

#if defined(__has_include)
#if __has_include(<sanitizer/common_interface_defs.h>)
#include <sanitizer/common_interface_defs.h>
#endif
#endif

#include "repmon/error.hpp"
#include "repmon/experiments/huge_pages.hpp"
#include "repmon/experiments/table_input.hpp"

namespace repmon::experiments {
namespace {

/// Writes all of `bytes` to `fd`; false when the pipe is gone.
bool WriteAll(int fd, const void* bytes, std::size_t size) {
  const char* p = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t wrote = ::write(fd, p, size);
    if (wrote < 0 && errno == EINTR) continue;
    if (wrote <= 0) return false;
    p += wrote;
    size -= static_cast<std::size_t>(wrote);
  }
  return true;
}

/// Buffered: the columns go through in blocks, not a system call per cell.
class PipeWriter {
 public:
  explicit PipeWriter(int fd) : fd_(fd) { buffer_.reserve(kBlock); }
  ~PipeWriter() { Flush(); }
  PipeWriter(const PipeWriter&) = delete;
  PipeWriter& operator=(const PipeWriter&) = delete;
  void Number(std::uint64_t value) { Bytes(&value, sizeof value); }
  void Text(const std::string& text) {
    Number(text.size());
    Bytes(text.data(), text.size());
  }
  void Bytes(const void* data, std::size_t size) {
    if (buffer_.size() + size > kBlock) Flush();
    if (size > kBlock) {
      if (ok_) ok_ = WriteAll(fd_, data, size);
      return;
    }
    buffer_.append(static_cast<const char*>(data), size);
  }
  void Flush() {
    if (ok_ && !buffer_.empty()) ok_ = WriteAll(fd_, buffer_.data(), buffer_.size());
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kBlock = 1 << 20;
  int fd_;
  bool ok_ = true;
  std::string buffer_;
};

class PipeReader {
 public:
  PipeReader(int fd, std::string source) : fd_(fd), source_(std::move(source)) {}
  std::uint64_t Number() {
    std::uint64_t value = 0;
    Bytes(&value, sizeof value);
    return value;
  }
  std::string Text() {
    std::string text(Length(kMaxCsvFileBytes), '\0');
    Bytes(text.data(), text.size());
    return text;
  }
  /// A length from the pipe, refused beyond `most` before anything is allocated for it.
  std::size_t Length(std::uint64_t most) {
    const std::uint64_t length = Number();
    if (length > most) Fail();
    return static_cast<std::size_t>(length);
  }
  void Bytes(void* data, std::size_t size) {
    char* p = static_cast<char*>(data);
    while (size > 0) {
      if (next_ == end_ && size >= buffer_.size()) {  // a long run: straight into its place
        const std::size_t got = ReadSome(p, size);
        p += got;
        size -= got;
        continue;
      }
      if (next_ == end_) Refill();
      const std::size_t take = std::min(size, end_ - next_);
      std::memcpy(p, buffer_.data() + next_, take);
      next_ += take;
      p += take;
      size -= take;
    }
  }
  /// The child's answer was cut off (it died) or out of bounds.
  [[noreturn]] void Fail() { throw Truncated{}; }
  struct Truncated {};

 private:
  /// Reads at least one byte and at most `size` into `data`; Fail at the pipe's end.
  std::size_t ReadSome(char* data, std::size_t size) {
    ssize_t got = 0;
    do {
      got = ::read(fd_, data, size);
    } while (got < 0 && errno == EINTR);
    if (got <= 0) Fail();
    return static_cast<std::size_t>(got);
  }
  void Refill() {
    end_ = ReadSome(buffer_.data(), buffer_.size());
    next_ = 0;
  }

  int fd_;
  std::string source_;
  std::vector<char> buffer_ = std::vector<char>(1 << 20);
  std::size_t next_ = 0, end_ = 0;
};

/// This process's address space now, from /proc (0 when it cannot be read).
[[maybe_unused]] unsigned long long AddressSpaceInUse() {
  std::ifstream statm("/proc/self/statm");
  unsigned long long pages = 0;
  statm >> pages;
  return pages * static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE));
}

#if defined(__SANITIZE_ADDRESS__)
#define REPMON_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define REPMON_ADDRESS_SANITIZER 1
#endif
#endif

/// The child's limits. Under AddressSanitizer (whose shadow memory is terabytes of address
/// space) there is no address-space limit, and a failure the child contains is not a death of
/// the process that runs it: libFuzzer's death callback, which would save the input as a
/// finding, is removed (the sanitizer's report still goes to stderr; scripts/fuzz.sh tells the
/// libraries' failures from ours by it).
void LimitChild() {
#ifdef REPMON_ADDRESS_SANITIZER
  __sanitizer_set_death_callback(nullptr);
#else
  const unsigned long long in_use = AddressSpaceInUse();
  if (in_use == 0) return;
  const rlimit limit{in_use + kMaxIsolatedReadBytes, in_use + kMaxIsolatedReadBytes};
  ::setrlimit(RLIMIT_AS, &limit);
#endif
}

/// What the child writes before each piece of its answer.
enum Tag : std::uint8_t { kWholeColumn = 1, kStreamedColumn = 2, kError = 3, kDone = 4 };

/// The child's side: each piece tagged, a streamed column's elements as they come.
class ChildPipe final : public ColumnPipe {
 public:
  explicit ChildPipe(PipeWriter& out) : out_(out) {}

  void Column(const TableColumn& column) override {
    Tag(kWholeColumn);
    out_.Text(column.name);
    const std::uint8_t kind = (column.numeric ? 1 : 0) | (column.integers ? 2 : 0);
    out_.Bytes(&kind, 1);
    out_.Number(column.numbers.size());
    out_.Bytes(column.numbers.data(), column.numbers.size() * sizeof(double));
    out_.Number(column.texts.size());
    for (const std::string& text : column.texts) out_.Text(text);
  }
  void BeginNumbers(const std::string& name, Elements elements, std::uint64_t count) override {
    Tag(kStreamedColumn);
    out_.Text(name);
    out_.Bytes(&elements, 1);
    out_.Number(count);
  }
  void Numbers(const void* elements, std::size_t count) override {
    out_.Bytes(elements, count * 8);
  }
  void Tag(std::uint8_t tag) { out_.Bytes(&tag, 1); }

 private:
  PipeWriter& out_;
};

[[noreturn]] void RunChild(int fd, const std::function<void(ColumnPipe&)>& read) {
  LimitChild();
  PipeWriter out(fd);
  ChildPipe pipe(out);
  try {
    read(pipe);
    pipe.Tag(kDone);
  } catch (const InputError& e) {
    pipe.Tag(kError);
    for (const std::string* part :
         {&e.message(), &e.where().file, &e.where().pointer, &e.where().parameter})
      out.Text(*part);
    out.Number(static_cast<std::uint64_t>(e.where().line));
    out.Number(static_cast<std::uint64_t>(e.where().column));
  } catch (...) {
    // No answer: the parent reports the library's failure.
  }
  out.Flush();
  ::_exit(0);  // no destructors, atexit handlers or leak checks of the parent's state
}

[[noreturn]] void ThrowAnswer(PipeReader& in) {
  std::string message = in.Text(), file = in.Text(), pointer = in.Text(), parameter = in.Text();
  const auto line = static_cast<long>(in.Number()), column = static_cast<long>(in.Number());
  throw InputError(std::move(message), ErrorPlace{std::move(file), line, column, std::move(pointer),
                                                  std::move(parameter)});
}

/// A whole column; `values` counts the numbers of the columns so far, against kMaxTableValues.
TableColumn ReadWholeColumn(PipeReader& in, std::uint64_t& values) {
  TableColumn column;
  column.name = in.Text();
  std::uint8_t kind = 0;
  in.Bytes(&kind, 1);
  column.numeric = (kind & 1) != 0;
  column.integers = (kind & 2) != 0;
  column.numbers.resize(in.Length(kMaxTableValues - values));
  values += column.numbers.size();
  in.Bytes(column.numbers.data(), column.numbers.size() * sizeof(double));
  column.texts.resize(in.Length(kMaxTableValues));
  for (std::string& text : column.texts) text = in.Text();
  return column;
}

/// A streamed column, taken in pieces into its reserved numbers (no zero-filled copy first).
TableColumn ReadStreamedColumn(PipeReader& in, std::uint64_t& values) {
  TableColumn column;
  column.name = in.Text();
  ColumnPipe::Elements elements{};
  in.Bytes(&elements, 1);
  if (elements != ColumnPipe::Elements::kDoubles && elements != ColumnPipe::Elements::kSigned &&
      elements != ColumnPipe::Elements::kUnsigned) {
    in.Fail();
  }
  const std::size_t count = in.Length(kMaxTableValues - values);
  values += count;
  // Doubles grow the column a piece at a time and are read into its new piece in place (from the
  // reader's buffer; a piece as long as the buffer bypasses it); integers go through a piece of
  // their own and are converted. The count is the file's claim, which a corrupt header makes
  // 10^8 while the child fails on the first piece: memory is reserved for at most kFirstReserve
  // values at once, then doubled as they come, never for the whole claim.
  constexpr std::size_t kPiece = 65536, kFirstReserve = std::size_t{8} << 20;  // 64 MiB
  auto make_room = [&](std::size_t size) {
    const std::size_t capacity = column.numbers.capacity();
    if (capacity >= size) return;
    const std::size_t grown = capacity == 0 ? kFirstReserve : 2 * capacity;
    ReserveLarge(column.numbers, std::min(count, std::max(size, grown)));
  };
  std::vector<std::int64_t> integers(elements == ColumnPipe::Elements::kSigned ? kPiece : 0);
  std::vector<std::uint64_t> unsigneds(elements == ColumnPipe::Elements::kUnsigned ? kPiece : 0);
  for (std::size_t done = 0; done < count;) {
    const std::size_t take = std::min(kPiece, count - done);
    make_room(done + take);
    if (elements == ColumnPipe::Elements::kDoubles) {
      column.numbers.resize(done + take);
      in.Bytes(column.numbers.data() + done, take * sizeof(double));
    } else if (elements == ColumnPipe::Elements::kSigned) {
      in.Bytes(integers.data(), take * sizeof(std::int64_t));
      column.AppendIntegers(integers.data(), take);
    } else {
      in.Bytes(unsigneds.data(), take * sizeof(std::uint64_t));
      column.AppendUnsigneds(unsigneds.data(), take);
    }
    done += take;
  }
  return column;
}

std::vector<TableColumn> ReadAnswer(PipeReader& in) {
  std::vector<TableColumn> columns;
  std::uint64_t values = 0;
  while (true) {
    std::uint8_t tag = 0;
    in.Bytes(&tag, 1);
    if (tag == kDone) return columns;
    if (tag == kError) ThrowAnswer(in);
    if (columns.size() >= kMaxTableColumns) in.Fail();
    if (tag == kWholeColumn) {
      columns.push_back(ReadWholeColumn(in, values));
    } else if (tag == kStreamedColumn) {
      columns.push_back(ReadStreamedColumn(in, values));
    } else {
      in.Fail();
    }
  }
}

}  // namespace

std::vector<TableColumn> ReadIsolated(const std::string& source, const std::string& library,
                                      const std::function<std::vector<TableColumn>()>& read) {
  return ReadIsolatedStreamed(source, library, [&](ColumnPipe& pipe) {
    for (const TableColumn& column : read()) pipe.Column(column);
  });
}

std::vector<TableColumn> ReadIsolatedStreamed(const std::string& source, const std::string& library,
                                              const std::function<void(ColumnPipe&)>& read) {
  int fds[2];
  if (::pipe(fds) != 0)
    throw InputError("cannot start the reader (" + std::string(std::strerror(errno)) + ")",
                     ErrorPlace::File(source));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw InputError("cannot start the reader (" + std::string(std::strerror(errno)) + ")",
                     ErrorPlace::File(source));
  }
  if (child == 0) {
    ::close(fds[0]);
    RunChild(fds[1], read);
  }
  ::close(fds[1]);
  PipeReader in(fds[0], source);
  std::vector<TableColumn> columns;
  bool answered = true;
  std::exception_ptr error;
  try {
    columns = ReadAnswer(in);
  } catch (const PipeReader::Truncated&) {
    answered = false;
  } catch (...) {
    error = std::current_exception();
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (error) std::rethrow_exception(error);
  if (!answered || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFSIGNALED(status)
                                ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                : "ended without an answer";
    throw InputError("the " + library + " library failed on this file (its reader " + how +
                         "; a corrupt file, or more memory than the limits allow?)",
                     ErrorPlace::File(source));
  }
  return columns;
}

}  // namespace repmon::experiments
