// gzip logs: the same table as the plain file, whatever the file's name; a corrupt, truncated or
// over-inflating stream refused naming the file.

#include "repmon/experiments/compressed_input.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"

namespace repmon::experiments {
namespace {

std::filesystem::path Scratch(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("repmon_gzip_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

void WriteGzip(const std::filesystem::path& path, const std::string& text) {
  gzFile out = gzopen(path.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(gzwrite(out, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(out), Z_OK);
}

std::string Log(int rows) {
  std::string text = "execution,y\n";
  for (int r = 0; r < rows; ++r) {
    text += "e" + std::to_string(r / 50) + "," + std::to_string(0.001 * r * r) + "\n";
  }
  return text;
}

TEST(GzipInput, ReadsTheSameTableAsThePlainFile) {
  const std::string text = Log(20000);
  const auto plain = Scratch("log.csv");
  const auto packed = Scratch("log.data");  // no .gz: recognised by its first bytes
  std::ofstream(plain) << text;
  WriteGzip(packed, text);
  EXPECT_TRUE(IsGzipFile(packed));
  EXPECT_FALSE(IsGzipFile(plain));
  const CsvTable a = ReadCsv(plain), b = ReadCsv(packed);
  ASSERT_EQ(a.RowCount(), 20000U);
  ASSERT_EQ(b.RowCount(), a.RowCount());
  for (std::size_t r = 0; r < a.RowCount(); r += 997) EXPECT_EQ(a.Row(r), b.Row(r));
  EXPECT_EQ(a.LineOf(19999), b.LineOf(19999));
  std::filesystem::remove_all(plain.parent_path());
}

TEST(GzipInput, RefusesCorruptTruncatedAndOverInflatingStreams) {
  const std::string text = Log(20000);
  const auto packed = Scratch("whole.gz");
  WriteGzip(packed, text);
  const auto size = std::filesystem::file_size(packed);
  std::string bytes(size, '\0');
  std::ifstream(packed, std::ios::binary).read(bytes.data(), static_cast<long>(size));
  const auto cut = Scratch("cut.gz");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, size / 2);
  try {
    ReadCsv(cut);
    ADD_FAILURE() << "a truncated stream was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.gz: the gzip stream is cut off"), std::string::npos)
        << e.what();
  }
  const auto corrupt = Scratch("corrupt.gz");
  std::ofstream(corrupt, std::ios::binary) << "\x1f\x8b" << std::string(100, 'x');
  EXPECT_THROW(ReadCsv(corrupt), InputError);
  // The inflated bytes are counted: a limit below them ends the stream with the limit's name.
  GzipInputBuffer small(packed, 1000);
  std::vector<char> chunk(4096);
  std::streamsize read = 0;
  for (std::streamsize got = 1; got > 0; read += got) {
    got = small.sgetn(chunk.data(), static_cast<std::streamsize>(chunk.size()));
  }
  EXPECT_LE(read, 1 << 16);  // one inflated chunk at most, then the stream ends
  try {
    small.ThrowIfFailed();
    ADD_FAILURE() << "the limit was not applied";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kMaxCsvFileBytes"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(packed.parent_path());
}

}  // namespace
}  // namespace repmon::experiments
