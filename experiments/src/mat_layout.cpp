// The MAT-file layout walk (mat_layout.hpp), by the format's description (MathWorks, "MAT-File
// Format", v5: a 128-byte header, then tagged data elements; a variable is a miMATRIX element,
// or a miCOMPRESSED element holding one as a zlib stream).

#include "mat_layout.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/table_input.hpp"

namespace repmon::experiments {
namespace {

// Data types and array classes of the v5 format.
constexpr std::uint32_t kMiInt8 = 1, kMiInt32 = 5, kMiUint32 = 6, kMiMatrix = 14,
                        kMiCompressed = 15;
constexpr std::uint32_t kCellClass = 1, kStructClass = 2, kObjectClass = 3, kSparseClass = 5,
                        kLastNumericClass = 15;
constexpr std::uint32_t kComplexFlag = 0x0800;
constexpr std::size_t kMaxRank = 64;
constexpr std::size_t kMaxNameBytes = 4096;

/// Bytes per element of a v5 data type; 0 for a type that is not numeric or text data.
std::uint64_t ElementBytes(std::uint32_t type) {
  switch (type) {
    case 1:
    case 2:
    case 16:  // miINT8, miUINT8, miUTF8
      return 1;
    case 3:
    case 4:
    case 17:  // miINT16, miUINT16, miUTF16
      return 2;
    case 5:
    case 6:
    case 7:
    case 18:  // miINT32, miUINT32, miSINGLE, miUTF32
      return 4;
    case 9:
    case 12:
    case 13:  // miDOUBLE, miINT64, miUINT64
      return 8;
    default:
      return 0;
  }
}

/// A word of the file in this machine's byte order (`swap`: the file's is the other one).
std::uint32_t InOrder(std::uint32_t raw, bool swap) {
  if (!swap) return raw;
  return (raw >> 24) | ((raw >> 8) & 0xFF00u) | ((raw << 8) & 0xFF0000u) | (raw << 24);
}

/// a * b, or the largest std::uint64_t when that overflows (a count no file can hold).
std::uint64_t Product(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a)
    return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}

std::uint64_t Padded(std::uint64_t bytes) {
  return (bytes + 7) / 8 * 8;
}

/// Bytes in sequence: a stretch of the file, or the inflated bytes of a compressed variable.
class ByteStream {
 public:
  virtual ~ByteStream() = default;
  /// Exactly `size` bytes into `out`; false when the stream ends first.
  virtual bool Read(void* out, std::size_t size) = 0;
  /// Passes over `size` bytes; false when the stream ends first.
  virtual bool Skip(std::uint64_t size) = 0;
};

class FileStream final : public ByteStream {
 public:
  FileStream(std::ifstream& file, std::uint64_t size) : file_(file), left_(size) {}
  bool Read(void* out, std::size_t size) override {
    if (size > left_) return false;
    left_ -= size;
    return static_cast<bool>(
        file_.read(static_cast<char*>(out), static_cast<std::streamsize>(size)));
  }
  bool Skip(std::uint64_t size) override {
    if (size > left_) return false;
    left_ -= size;
    return static_cast<bool>(file_.seekg(static_cast<std::streamoff>(size), std::ios::cur));
  }

 private:
  std::ifstream& file_;
  std::uint64_t left_;
};

/// The zlib stream of `compressed` file bytes, inflated block by block (never held whole).
class InflateStream final : public ByteStream {
 public:
  InflateStream(ByteStream& file, std::uint64_t compressed) : file_(file), compressed_(compressed) {
    if (inflateInit(&zlib_) != Z_OK) throw std::bad_alloc();
  }
  ~InflateStream() override { inflateEnd(&zlib_); }
  InflateStream(const InflateStream&) = delete;
  InflateStream& operator=(const InflateStream&) = delete;

  bool Read(void* out, std::size_t size) override {
    auto* to = static_cast<unsigned char*>(out);
    while (size > 0) {
      if (next_ == end_ && !Refill()) return false;
      const std::size_t take = std::min<std::size_t>(size, end_ - next_);
      std::memcpy(to, output_.data() + next_, take);
      to += take;
      next_ += take;
      size -= take;
    }
    return true;
  }
  bool Skip(std::uint64_t size) override {
    while (size > 0) {
      if (next_ == end_ && !Refill()) return false;
      const std::size_t take =
          static_cast<std::size_t>(std::min<std::uint64_t>(size, end_ - next_));
      next_ += take;
      size -= take;
    }
    return true;
  }

 private:
  bool Refill() {
    if (ended_) return false;
    zlib_.next_out = output_.data();
    zlib_.avail_out = static_cast<uInt>(output_.size());
    while (zlib_.avail_out == output_.size()) {
      if (zlib_.avail_in == 0) {
        const std::size_t take =
            static_cast<std::size_t>(std::min<std::uint64_t>(compressed_, input_.size()));
        if (take == 0 || !file_.Read(input_.data(), take)) return false;
        compressed_ -= take;
        zlib_.next_in = input_.data();
        zlib_.avail_in = static_cast<uInt>(take);
      }
      const int status = inflate(&zlib_, Z_NO_FLUSH);
      if (status == Z_STREAM_END) ended_ = true;
      if (status != Z_OK && status != Z_STREAM_END && status != Z_BUF_ERROR) return false;
      if (ended_) break;
    }
    next_ = 0;
    end_ = output_.size() - zlib_.avail_out;
    return end_ > 0;
  }

  ByteStream& file_;
  std::uint64_t compressed_;
  z_stream zlib_{};
  bool ended_ = false;
  std::array<unsigned char, 1 << 16> input_{};
  std::array<unsigned char, 1 << 16> output_{};
  std::size_t next_ = 0, end_ = 0;
};

/// One element's tag. A small element (its length in the tag's upper half) holds its up to four
/// bytes in the tag itself.
struct Tag {
  std::uint32_t type = 0;
  std::uint32_t bytes = 0;
  bool small = false;
  std::array<unsigned char, 4> inline_bytes{};
};

/// The walk through one top-level variable: every nested element is checked to lie inside what
/// contains it, and every array's declared size against the bytes of its data.
class VariableWalk {
 public:
  VariableWalk(ByteStream& in, bool swap, const std::string& source, std::uint64_t at)
      : in_(in), swap_(swap), source_(source), at_(at) {}

  /// The contents of a miMATRIX element of `bytes` bytes.
  void Matrix(std::uint64_t bytes, int depth) {
    if (depth > kMaxMatNesting)
      Fail("nests arrays more than " + std::to_string(kMaxMatNesting) + " deep");
    std::uint64_t left = bytes;
    if (left == 0) return;  // an empty array
    std::array<std::uint32_t, 2> flags{};
    Expect(Next(left), kMiUint32, "array flags", flags.data(), sizeof flags, left);
    const std::uint32_t array_class = Word(flags[0]) & 0xFF;
    const bool complex = (Word(flags[0]) & kComplexFlag) != 0;
    // Function handles and opaque objects (MATLAB's string, table, datetime: no dimensions
    // element) have layouts of their own, which matio does not read as data: passed over whole.
    if (array_class < kCellClass || array_class > kLastNumericClass) return Pass(left);
    const std::uint64_t count = Dimensions(left);
    Name(left, depth);
    if (array_class == kCellClass) {
      Arrays(count, left, depth, "cells");
    } else if (array_class == kStructClass || array_class == kObjectClass) {
      if (array_class == kObjectClass) Expect(Next(left), kMiInt8, "class name", nullptr, 0, left);
      const std::uint64_t fields = Fields(left);
      Arrays(fields == 0 ? 0 : Product(count, fields), left, depth, "field values");
    } else if (array_class != kSparseClass) {  // a sparse matrix's parts are sized by their tags
      Data(count, left, "real part");
      if (complex) Data(count, left, "imaginary part");
    }
    Pass(left);
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    const std::string where = "the variable at byte " + std::to_string(at_) +
                              (name_.empty() ? "" : " ('" + EchoText(name_) + "')");
    throw InputError(where + " " + what + " (a corrupt or cut-off file?)",
                     ErrorPlace::File(source_));
  }
  std::uint32_t Word(std::uint32_t raw) const { return InOrder(raw, swap_); }
  void Read(void* out, std::size_t size) {
    if (!in_.Read(out, size)) Fail("ends before its declared length");
  }
  void Pass(std::uint64_t size) {
    if (!in_.Skip(size)) Fail("ends before its declared length");
  }

  /// The next element's tag inside an array with `left` bytes to go (reduced by the tag).
  Tag Next(std::uint64_t& left) {
    if (left < 8) Fail("holds an element cut off by the end of its array");
    std::array<std::uint32_t, 2> words{};
    Read(words.data(), sizeof words);
    left -= 8;
    Tag tag;
    const std::uint32_t first = Word(words[0]);
    if ((first >> 16) != 0) {
      tag.small = true;
      tag.type = first & 0xFFFF;
      tag.bytes = first >> 16;
      if (tag.bytes > 4) Fail("holds a small element of " + std::to_string(tag.bytes) + " bytes");
      std::memcpy(tag.inline_bytes.data(), &words[1], 4);
      return tag;
    }
    tag.type = first;
    tag.bytes = Word(words[1]);
    if (tag.bytes > left)
      Fail("holds an element of " + std::to_string(tag.bytes) + " bytes where its array has " +
           std::to_string(left) + " left");
    return tag;
  }

  /// Up to `want` bytes of the element's data into `out`; the rest and its padding passed over.
  void Body(const Tag& tag, void* out, std::size_t want, std::uint64_t& left) {
    want = std::min<std::size_t>(want, tag.bytes);
    if (tag.small) {
      if (out != nullptr && want > 0) std::memcpy(out, tag.inline_bytes.data(), want);
      return;
    }
    if (out == nullptr) want = 0;
    if (want > 0) Read(out, want);
    const std::uint64_t padded = std::min<std::uint64_t>(Padded(tag.bytes), left);
    Pass(padded - want);
    left -= padded;
  }
  void Expect(const Tag& tag, std::uint32_t type, const char* what, void* out, std::size_t want,
              std::uint64_t& left) {
    if (tag.type != type || tag.bytes < want)
      Fail(std::string("has a malformed ") + what + " element (type " + std::to_string(tag.type) +
           ", " + std::to_string(tag.bytes) + " bytes)");
    Body(tag, out, want, left);
  }

  /// The element count the dimensions declare.
  std::uint64_t Dimensions(std::uint64_t& left) {
    const Tag tag = Next(left);
    if (tag.type != kMiInt32 || tag.bytes % 4 != 0 || tag.bytes < 8 || tag.bytes > 4 * kMaxRank)
      Fail("has malformed dimensions (type " + std::to_string(tag.type) + ", " +
           std::to_string(tag.bytes) + " bytes)");
    std::vector<std::uint32_t> dims(tag.bytes / 4);
    Body(tag, dims.data(), tag.bytes, left);
    std::uint64_t count = 1;
    dims_.clear();
    for (const std::uint32_t raw : dims) {
      const auto dim = static_cast<std::int32_t>(Word(raw));
      if (dim < 0) Fail("has a negative dimension (" + std::to_string(dim) + ")");
      count = Product(count, static_cast<std::uint64_t>(dim));
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on `"x" + number`.
      if (!dims_.empty()) dims_.append("x");
      dims_.append(std::to_string(dim));
    }
    return count;
  }

  void Name(std::uint64_t& left, int depth) {
    const Tag tag = Next(left);
    if (tag.type != kMiInt8)
      Fail("has a malformed name element (type " + std::to_string(tag.type) + ")");
    std::string name(std::min<std::size_t>(tag.bytes, kMaxNameBytes), '\0');
    Body(tag, name.data(), name.size(), left);
    if (depth == 0) name_ = name.substr(0, name.find('\0'));
  }

  /// A data element that must hold `count` elements.
  void Data(std::uint64_t count, std::uint64_t& left, const char* part) {
    const Tag tag = Next(left);
    const std::uint64_t size = ElementBytes(tag.type);
    if (size == 0)
      Fail(std::string("has a ") + part + " of unknown type " + std::to_string(tag.type));
    if (tag.bytes / size < count)
      Fail("declares " + dims_ + " elements, but its " + part + " holds " +
           std::to_string(tag.bytes) + " bytes");
    Body(tag, nullptr, 0, left);
  }

  /// A struct's field names; returns their number.
  std::uint64_t Fields(std::uint64_t& left) {
    std::int32_t length = 0;
    const Tag length_tag = Next(left);
    Expect(length_tag, kMiInt32, "field name length", &length, sizeof length, left);
    length = static_cast<std::int32_t>(Word(static_cast<std::uint32_t>(length)));
    const Tag names = Next(left);
    if (names.type != kMiInt8 || (names.bytes > 0 && length <= 0))
      Fail("has malformed field names (type " + std::to_string(names.type) + ", length " +
           std::to_string(length) + ")");
    const std::uint64_t fields =
        names.bytes == 0 ? 0 : names.bytes / static_cast<std::uint64_t>(length);
    if (fields > kMaxTableColumns)
      Fail("is a struct of " + std::to_string(fields) + " fields, more than " +
           std::to_string(kMaxTableColumns) + " (docs/limits.md)");
    Body(names, nullptr, 0, left);
    return fields;
  }

  /// `count` nested arrays (cells, or struct field values), each walked in turn.
  void Arrays(std::uint64_t count, std::uint64_t& left, int depth, const char* what) {
    if (count > left / 8)
      Fail("declares " + std::to_string(count) + " " + what + " in " + std::to_string(left) +
           " bytes (each takes at least 8)");
    for (std::uint64_t i = 0; i < count; ++i) {
      const Tag tag = Next(left);
      if (tag.type != kMiMatrix || tag.small)
        Fail(std::string("holds ") + what + " that are not arrays (type " +
             std::to_string(tag.type) + ")");
      Matrix(tag.bytes, depth + 1);
      left -= tag.bytes;
      const std::uint64_t padding = std::min<std::uint64_t>(Padded(tag.bytes) - tag.bytes, left);
      Pass(padding);
      left -= padding;
    }
  }

  ByteStream& in_;
  bool swap_;
  const std::string& source_;
  std::uint64_t at_;
  std::string name_;
  std::string dims_;
};

/// One top-level v5 element whose `bytes` bytes follow in `body`: a variable is walked, any
/// other element passed over (as matio does).
void CheckVariable(ByteStream& body, std::uint32_t type, std::uint64_t bytes, bool swap,
                   const std::string& source, std::uint64_t at) {
  if (type == kMiMatrix) return VariableWalk(body, swap, source, at).Matrix(bytes, 0);
  if (type != kMiCompressed) return;
  InflateStream inflated(body, bytes);
  std::array<std::uint32_t, 2> inner{};
  if (!inflated.Read(inner.data(), sizeof inner))
    throw InputError("the compressed variable at byte " + std::to_string(at) +
                         " does not inflate (a corrupt or cut-off file?)",
                     ErrorPlace::File(source));
  if (InOrder(inner[0], swap) != kMiMatrix) return;
  VariableWalk(inflated, swap, source, at).Matrix(InOrder(inner[1], swap), 0);
}

/// A v5 file after its 128-byte header: each top-level element in turn.
void CheckVersion5(std::ifstream& file, std::uint64_t size, bool swap, const std::string& source) {
  for (std::uint64_t at = 128; size - at >= 8;) {
    std::array<std::uint32_t, 2> words{};
    if (!file.seekg(static_cast<std::streamoff>(at)) ||
        !file.read(reinterpret_cast<char*>(words.data()), sizeof words))
      return;
    const std::uint32_t type = InOrder(words[0], swap);
    const std::uint64_t bytes = InOrder(words[1], swap);
    if (bytes > size - at - 8)
      throw InputError("the variable at byte " + std::to_string(at) + " declares " +
                           std::to_string(bytes) + " bytes, but the file holds " +
                           std::to_string(size - at - 8) + " after its tag (a cut-off file?)",
                       ErrorPlace::File(source));
    FileStream body(file, bytes);
    CheckVariable(body, type, bytes, swap, source, at);
    at += 8 + bytes;
    if (type != kMiCompressed) at += std::min<std::uint64_t>(Padded(bytes) - bytes, size - at);
  }
}

}  // namespace

void CheckMatLayout(const std::string& source) {
  std::ifstream file(source, std::ios::binary | std::ios::ate);
  if (!file) return;  // matio's open reports it
  const auto size = static_cast<std::uint64_t>(file.tellg());
  std::array<char, 128> header{};
  if (size < header.size() || !file.seekg(0) || !file.read(header.data(), header.size())) return;
  const bool native = header[126] == 'I' && header[127] == 'M';
  const bool swap = header[126] == 'M' && header[127] == 'I';
  std::uint16_t version = 0;
  std::memcpy(&version, &header[124], sizeof version);
  if (swap) version = static_cast<std::uint16_t>((version >> 8) | (version << 8));
  if ((native || swap) && version == 0x0100) CheckVersion5(file, size, swap, source);
}

}  // namespace repmon::experiments
