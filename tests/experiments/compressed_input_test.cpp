// Compressed logs: gzip and zstd give the same table as the plain file, whatever the file's
// name; a corrupt, cut-off or over-decompressing stream is refused naming the file.

#include "repmon/experiments/compressed_input.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gzip_file.hpp"
#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {
namespace {

using repmon::testing::WriteGzip;

std::filesystem::path Scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("repmon_gzip_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Two zstd frames one after the other (a file appended to), as `zstd` writes each.
void WriteZstd(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  const std::size_t half = text.size() / 2;
  for (const std::string& part : {text.substr(0, half), text.substr(half)}) {
    std::string frame(ZSTD_compressBound(part.size()), '\0');
    const std::size_t size = ZSTD_compress(frame.data(), frame.size(), part.data(), part.size(), 3);
    ASSERT_EQ(ZSTD_isError(size), 0U);
    out.write(frame.data(), static_cast<std::streamsize>(size));
  }
}

std::string Log(int rows) {
  std::string text = "execution,y\n";
  for (int r = 0; r < rows; ++r) {
    text += "e" + std::to_string(r / 50) + "," + std::to_string(0.001 * r * r) + "\n";
  }
  return text;
}

/// A compressed file's table read through `inflater` (ReadCsv takes the fastest the build has).
CsvTable ReadThrough(const std::filesystem::path& path, GzipInflater inflater) {
  const auto buffer = OpenDecompressing(path, CompressionOf(path), kMaxCsvFileBytes, inflater);
  std::istream in(buffer.get());
  try {
    CsvTable table = ParseCsv(in, path.string());
    buffer->ThrowIfFailed();
    return table;
  } catch (const InputError&) {
    buffer->ThrowIfFailed();
    throw;
  }
}

// Both inflaters: zlib, and the build's fastest (ISA-L where found).
constexpr GzipInflater kInflaters[] = {GzipInflater::kZlib, GzipInflater::kFastest};

TEST(CompressedInput, ReadsTheSameTableAsThePlainFile) {
  const std::string text = Log(20000);
  const auto plain = Scratch("log.csv");
  const auto gzip = Scratch("log.data");  // no extension: recognised by the first bytes
  const auto zstd = Scratch("log.bin");
  std::ofstream(plain) << text;
  WriteGzip(gzip, text);
  WriteZstd(zstd, text);
  EXPECT_EQ(CompressionOf(gzip), Compression::kGzip);
  EXPECT_EQ(CompressionOf(zstd), Compression::kZstd);
  EXPECT_EQ(CompressionOf(plain), Compression::kNone);
  const CsvTable a = ReadCsv(plain);
  ASSERT_EQ(a.RowCount(), 20000U);
  for (const auto& [packed, inflater] :
       {std::pair{gzip, GzipInflater::kZlib}, std::pair{gzip, GzipInflater::kFastest},
        std::pair{zstd, GzipInflater::kFastest}}) {
    const CsvTable b = ReadThrough(packed, inflater);
    ASSERT_EQ(b.RowCount(), a.RowCount()) << packed;
    for (std::size_t r = 0; r < a.RowCount(); r += 997) EXPECT_EQ(a.Row(r), b.Row(r));
    EXPECT_EQ(a.LineOf(19999), b.LineOf(19999));
  }
  std::filesystem::remove_all(plain.parent_path());
}

std::string Bytes(const std::filesystem::path& path) {
  std::string bytes(std::filesystem::file_size(path), '\0');
  std::ifstream(path, std::ios::binary).read(bytes.data(), static_cast<long>(bytes.size()));
  return bytes;
}

// gzip members one after another (files appended to one another, as `cat a.gz b.gz` makes)
// read as their texts joined, as zlib's gzread reads them; bytes after the last member that are
// not a member (a tape's padding) are left, as gzread leaves them. A member with a wrong CRC is
// refused. Each by zlib and by the build's fastest inflater (ISA-L where found).
TEST(CompressedInput, ConcatenatedGzipMembersReadAsOneText) {
  const std::string text = Log(30000);
  // Members of many sizes: an empty one, a few bytes, one cut mid-line, a large rest.
  std::string members;
  std::size_t at = 0;
  const auto member = Scratch("member.gz");
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{4096},
                                 std::size_t{65536}, std::size_t{100003}, std::string::npos}) {
    WriteGzip(member, text.substr(at, size));
    members += Bytes(member);
    at = size == std::string::npos ? text.size() : at + size;
  }
  const auto plain = Scratch("joined.csv"), joined = Scratch("joined.gz");
  std::ofstream(plain, std::ios::binary) << text;
  std::ofstream(joined, std::ios::binary) << members + std::string(512, '\0');
  const CsvTable a = ReadCsv(plain);
  for (const GzipInflater inflater : kInflaters) {
    const CsvTable b = ReadThrough(joined, inflater);
    ASSERT_EQ(b.RowCount(), a.RowCount());
    for (std::size_t r = 0; r < a.RowCount(); ++r) ASSERT_EQ(a.Row(r), b.Row(r)) << r;
  }
  WriteGzip(member, text);
  std::string damaged = Bytes(member);
  damaged[damaged.size() - 6] = static_cast<char>(damaged[damaged.size() - 6] ^ 0x55);  // its CRC
  const auto bad_crc = Scratch("bad_crc.gz");
  std::ofstream(bad_crc, std::ios::binary) << damaged;
  for (const GzipInflater inflater : kInflaters) {
    try {
      ReadThrough(bad_crc, inflater);
      ADD_FAILURE() << "a wrong CRC was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad_crc.gz: not a readable gzip stream"),
                std::string::npos)
          << e.what();
    }
  }
  std::filesystem::remove_all(plain.parent_path());
}

// The first half of a compressed file, as a copy cut off mid-transfer leaves it.
std::filesystem::path CutCopy(const std::filesystem::path& whole, const std::string& name) {
  const auto size = std::filesystem::file_size(whole);
  std::string bytes(size, '\0');
  std::ifstream(whole, std::ios::binary).read(bytes.data(), static_cast<long>(size));
  const auto cut = Scratch(name);
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, size / 2);
  return cut;
}

void ExpectRefused(const std::filesystem::path& path, const std::string& fragment) {
  for (const GzipInflater inflater : kInflaters) {
    try {
      ReadThrough(path, inflater);
      ADD_FAILURE() << path << " was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
}

TEST(CompressedInput, RefusesCorruptCutOffAndOverDecompressingStreams) {
  const std::string text = Log(20000);
  const auto gzip = Scratch("whole.gz");
  const auto zstd = Scratch("whole.zst");
  WriteGzip(gzip, text);
  WriteZstd(zstd, text);
  ExpectRefused(CutCopy(gzip, "cut.gz"), "cut.gz: the gzip stream is cut off");
  ExpectRefused(CutCopy(zstd, "cut.zst"), "cut.zst: the zstd stream is cut off");
  const auto corrupt_gzip = Scratch("corrupt.gz");
  std::ofstream(corrupt_gzip, std::ios::binary) << "\x1f\x8b" << std::string(100, 'x');
  ExpectRefused(corrupt_gzip, "corrupt.gz: not a readable gzip stream");
  const auto corrupt_zstd = Scratch("corrupt.zst");
  std::ofstream(corrupt_zstd, std::ios::binary) << "\x28\xb5\x2f\xfd" << std::string(100, 'x');
  ExpectRefused(corrupt_zstd, "corrupt.zst: not a readable zstd stream");
  // The decompressed bytes are counted: a limit below them ends the stream with the limit's name.
  for (const auto& [path, compression] :
       {std::pair{gzip, Compression::kGzip}, std::pair{zstd, Compression::kZstd}}) {
    const auto small = OpenDecompressing(path, compression, 1000);
    std::vector<char> chunk(4096);
    std::streamsize read = 0;
    for (std::streamsize got = 1; got > 0; read += got) {
      got = small->sgetn(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    }
    EXPECT_LE(read, 1 << 16);  // one chunk at most, then the stream ends
    try {
      small->ThrowIfFailed();
      ADD_FAILURE() << "the limit was not applied to " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("kMaxCsvFileBytes"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(gzip.parent_path());
}

}  // namespace
}  // namespace repmon::experiments
