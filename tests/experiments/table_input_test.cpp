// Logs in columnar files (HDF5, MAT v5 and v7.3, a folder of .npy columns) read as the same table
// as the CSV file of the same cells; their bad forms refused naming the file and the place; and
// binary files of kinds repmon does not read named as such, with no byte of them echoed. The
// files are written with the formats' own libraries (HDF5, matio) or by the format's
// specification (npy), not by repmon.

#include "repmon/experiments/table_input.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <set>

#include <cstdlib>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "repmon/error.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/file_io.hpp"
#include "repmon/experiments/isolated_read.hpp"
#include "repmon/experiments/label_set.hpp"
#include "repmon/experiments/table_blocks.hpp"
#include "repmon/experiments/table_input.hpp"
#include "test_paths.hpp"

#ifdef REPMON_HAVE_HDF5
#include <hdf5.h>
#endif
#ifdef REPMON_HAVE_MATIO
#include <matio.h>
#include <zlib.h>
#endif

namespace repmon::experiments {
namespace {

/// The log every format stores: an integer execution id, a task name and two measured columns.
struct Log {
  std::vector<long long> execution;
  std::vector<std::string> task;
  std::vector<double> y, speed;
};

Log MakeLog() {
  Log log;
  for (int r = 0; r < 300; ++r) {
    log.execution.push_back(r / 30);
    log.task.push_back(r / 30 % 2 == 0 ? "pick-and-place" : "stop-and-go");
    log.y.push_back(std::sin(0.37 * r) * 1.0e3 / 7.0 + 1e-9 * r);
    log.speed.push_back(std::exp(0.01 * r) - 1.0 / 3.0);
  }
  return log;
}

class Scratch {
 public:
  Scratch()
      : dir_(std::filesystem::temp_directory_path() /
             ("repmon_table_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~Scratch() { std::filesystem::remove_all(dir_); }
  std::filesystem::path operator/(const std::string& name) const { return dir_ / name; }
  std::filesystem::path Write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }

 private:
  std::filesystem::path dir_;
};

std::string CsvOf(const Log& log) {
  std::string text = "execution,task,y,speed\n";
  for (std::size_t r = 0; r < log.y.size(); ++r) {
    text += std::to_string(log.execution[r]) + "," + log.task[r] + "," + FormatNumber(log.y[r]) +
            "," + FormatNumber(log.speed[r]) + "\n";
  }
  return text;
}

/// Every cell and every numeric column of `table` equal to those of `expected`.
void ExpectSameTable(const CsvTable& table, const CsvTable& expected) {
  ASSERT_EQ(table.RowCount(), expected.RowCount());
  for (const std::string& name : expected.header) {
    const std::size_t c = table.ColumnIndex(name), e = expected.ColumnIndex(name);
    EXPECT_EQ(table.TextColumn(c), expected.TextColumn(e)) << name;
    if (name != "task") {
      const Eigen::VectorXd a = table.NumericColumn(c), b = expected.NumericColumn(e);
      for (Eigen::Index i = 0; i < a.size(); ++i) ASSERT_EQ(a(i), b(i)) << name << " " << i;
    }
  }
}

// --- npy, by the format's specification ----------------------------------------------------

std::string NpyFile(const std::string& descr, const std::string& shape, const std::string& data) {
  std::string header =
      "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::string file("\x93NUMPY\x01\x00", 8);
  file += static_cast<char>(header.size() & 0xFF);
  file += static_cast<char>(header.size() >> 8);
  return file + header + data;
}

template <typename T>
std::string Bytes(const std::vector<T>& values) {
  std::string bytes(values.size() * sizeof(T), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

std::string Utf32(const std::vector<std::string>& texts, std::size_t width) {
  std::string bytes;
  for (const std::string& text : texts) {
    for (std::size_t k = 0; k < width; ++k) {
      const char32_t point = k < text.size() ? static_cast<unsigned char>(text[k]) : 0;
      bytes.append(reinterpret_cast<const char*>(&point), 4);
    }
  }
  return bytes;
}

void WriteNpyFolder(const Scratch& scratch, const std::string& folder, const Log& log) {
  std::filesystem::create_directories(scratch / folder);
  const std::string n = "(" + std::to_string(log.y.size()) + ",)";
  scratch.Write(folder + "/execution.npy", NpyFile("<i8", n, Bytes(log.execution)));
  scratch.Write(folder + "/task.npy", NpyFile("<U14", n, Utf32(log.task, 14)));
  scratch.Write(folder + "/y.npy", NpyFile("<f8", n, Bytes(log.y)));
  scratch.Write(folder + "/speed.npy", NpyFile("<f8", n, Bytes(log.speed)));
  scratch.Write(folder + "/notes.txt", "not a column");
}

TEST(TableInput, NpyFolderReadsAsTheCsvFile) {
  const Scratch scratch;
  const Log log = MakeLog();
  WriteNpyFolder(scratch, "npy", log);
  const CsvTable csv = ReadTable(scratch.Write("log.csv", CsvOf(log)).string(), {});
  const CsvTable npy = ReadTable((scratch / "npy").string(), {});
  EXPECT_EQ(npy.header,
            (std::vector<std::string>{"execution", "speed", "task", "y"}));  // name order
  ExpectSameTable(npy, csv);
  // Only the columns asked for are read; one not there is named with those that are.
  const CsvTable some = ReadTable((scratch / "npy").string(), {{"y"}, CsvDelimiter::kComma});
  EXPECT_EQ(some.header, std::vector<std::string>{"y"});
  try {
    ReadTable((scratch / "npy").string(), {{"tau"}, CsvDelimiter::kComma});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'tau' (columns: execution, speed, task, y)"),
              std::string::npos)
        << e.what();
  }
}

/// The blocks of `location` (`block_rows` at a time) against the whole table: the same cells
/// and names of rows, in order, and nothing after the last block.
void ExpectBlocksOfTheTable(const std::string& location, std::size_t block_rows) {
  SCOPED_TRACE(location + " in blocks of " + std::to_string(block_rows));
  const CsvTable whole = ReadTable(location, {});
  const auto blocks = OpenTableBlocks(location, {});
  EXPECT_EQ(blocks->Layout().header, whole.header);
  EXPECT_EQ(blocks->Layout().RowCount(), 0u);
  std::size_t row = 0;
  for (CsvTable block = blocks->Next(block_rows); block.RowCount() > 0;
       block = blocks->Next(block_rows)) {
    ASSERT_LE(block.RowCount(), block_rows);
    EXPECT_EQ(block.header, whole.header);
    for (std::size_t r = 0; r < block.RowCount(); ++r, ++row) {
      ASSERT_LT(row, whole.RowCount());
      EXPECT_EQ(block.Row(r), whole.Row(row));
      EXPECT_EQ(block.RowName(r), whole.RowName(row));
    }
  }
  EXPECT_EQ(row, whole.RowCount());
  EXPECT_EQ(blocks->Next(block_rows).RowCount(), 0u);
}

TEST(TableInput, BlocksOfCsvAndNpyLogsAreTheRowsOfTheWholeTable) {
  const Scratch scratch;
  const Log log = MakeLog();
  WriteNpyFolder(scratch, "npy", log);
  // Comments, blank lines, CRLF line ends and a quoted cell over two lines: lines and rows part.
  std::string csv = CsvOf(log);
  csv.insert(csv.find('\n', 200) + 1, "# a comment\n\n");
  csv.insert(csv.find('\n', 600) + 1, "7,\"two\nlines\",1,2\r\n");
  const std::string csv_file = scratch.Write("log.csv", "\xEF\xBB\xBF" + csv).string();
  for (const std::size_t block_rows : {1, 2, 7, 299, 300, 301, 100000}) {
    ExpectBlocksOfTheTable(csv_file, block_rows);
    ExpectBlocksOfTheTable((scratch / "npy").string(), block_rows);
  }
  EXPECT_TRUE(OpenTableBlocks((scratch / "npy").string(), {})->ReadsInBlocks());
}

TEST(TableInput, NpyBlocksRefuseWhatTheWholeReaderRefuses) {
  const Scratch scratch;
  std::filesystem::create_directories(scratch / "bad");
  scratch.Write("bad/a.npy", NpyFile("<f8", "(3,)", Bytes(std::vector<double>{1, 2, 3})));
  scratch.Write("bad/b.npy", NpyFile("<f8", "(2,)", Bytes(std::vector<double>{1, 2})));
  std::filesystem::create_directories(scratch / "cut");
  scratch.Write("cut/a.npy", NpyFile("<f8", "(3,)", Bytes(std::vector<double>{1, 2})));
  for (const std::string folder : {"bad", "cut"}) {
    std::string whole, blocks;
    try {
      ReadTable((scratch / folder).string(), {});
    } catch (const InputError& e) {
      whole = e.what();
    }
    try {
      OpenTableBlocks((scratch / folder).string(), {});
    } catch (const InputError& e) {
      blocks = e.what();
    }
    EXPECT_FALSE(whole.empty()) << folder;
    EXPECT_EQ(blocks, whole);
  }
}

// The set of labels against std::set on labels that repeat, of any length, the empty one too.
TEST(LabelSet, HoldsEveryLabelOnceAsAStdSetDoes) {
  LabelSet labels;
  std::set<std::string> expected;
  std::uint64_t state = 12345;
  for (int k = 0; k < 20000; ++k) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const std::string label = std::string((state >> 60) % 4, 'x') + std::to_string(state >> 52);
    EXPECT_EQ(labels.Insert(label), expected.insert(label).second) << label;
  }
  EXPECT_EQ(labels.size(), expected.size());
  EXPECT_LT(expected.size(), 20000u);  // some came back
  for (const std::string& label : expected) EXPECT_FALSE(labels.Insert(label));
}

TEST(TableInput, NpyTypesAndByteOrdersReadAsTheirValues) {
  const Scratch scratch;
  std::filesystem::create_directories(scratch / "types");
  scratch.Write("types/a_i2.npy",
                NpyFile("<i2", "(3,)", Bytes(std::vector<std::int16_t>{-7, 0, 32767})));
  scratch.Write("types/b_u1.npy",
                NpyFile("|u1", "(3,)", Bytes(std::vector<std::uint8_t>{0, 200, 255})));
  scratch.Write("types/c_f4.npy",
                NpyFile("<f4", "(3, 1)", Bytes(std::vector<float>{0.5f, -1.25f, 3.0f})));
  scratch.Write(
      "types/d_be.npy",
      NpyFile(">i4", "(3,)", std::string("\xff\xff\xff\xfe\x00\x00\x01\x00\x00\x00\x00\x05", 12)));
  scratch.Write("types/e_b1.npy", NpyFile("|b1", "(3,)", std::string("\x01\x00\x01", 3)));
  scratch.Write("types/f_S.npy", NpyFile("|S3", "(3,)", std::string("ab\0xyzq\0\0", 9)));
  // Integers beyond 2^53 keep their exact text (a double would round them); the rows before
  // the large one too.
  scratch.Write(
      "types/g_big.npy",
      NpyFile("<i8", "(3,)", Bytes(std::vector<std::int64_t>{-3, 9007199254740993LL, 7})));
  // The same when the first value is the large one (found by fuzzing: the texts were then not
  // kept, and a second large value converted the first's double to an integer out of range).
  scratch.Write("types/h_first.npy",
                NpyFile("<u8", "(3,)",
                        Bytes(std::vector<std::uint64_t>{12494200000000000001ULL, 2,
                                                         18446744073709551615ULL})));
  const CsvTable table = ReadTable((scratch / "types").string(), {});
  EXPECT_EQ(table.TextColumn(6), (std::vector<std::string>{"-3", "9007199254740993", "7"}));
  EXPECT_EQ(table.TextColumn(7),
            (std::vector<std::string>{"12494200000000000001", "2", "18446744073709551615"}));
  EXPECT_EQ(table.TextColumn(0), (std::vector<std::string>{"-7", "0", "32767"}));
  EXPECT_EQ(table.TextColumn(1), (std::vector<std::string>{"0", "200", "255"}));
  EXPECT_EQ(table.TextColumn(2), (std::vector<std::string>{"0.5", "-1.25", "3"}));
  EXPECT_EQ(table.TextColumn(3), (std::vector<std::string>{"-2", "256", "5"}));
  EXPECT_EQ(table.TextColumn(4), (std::vector<std::string>{"1", "0", "1"}));
  EXPECT_EQ(table.TextColumn(5), (std::vector<std::string>{"ab", "xyz", "q"}));
}

void ExpectRefused(const std::function<void()>& read, const std::string& part) {
  try {
    read();
    FAIL() << "accepted; expected: " << part;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(TableInput, BadNpyColumnsAreRefusedNamingTheFile) {
  const Scratch scratch;
  const std::string y = NpyFile("<f8", "(4,)", Bytes(std::vector<double>{1, 2, 3, 4}));
  const auto folder = [&](const std::string& name, const std::string& bytes) {
    std::filesystem::create_directories(scratch / name);
    scratch.Write(name + "/y.npy", y);
    scratch.Write(name + "/x.npy", bytes);
    return [path = (scratch / name).string()] { ReadTable(path, {}); };
  };
  ExpectRefused(folder("cut", y.substr(0, y.size() - 3)),
                "x.npy: the file is cut off: its header announces 4 elements, it holds 3");
  ExpectRefused(folder("huge", NpyFile("<f8", "(1000000000,)", Bytes(std::vector<double>{1}))),
                "x.npy: the array announces 1000000000 elements");
  ExpectRefused(folder("ragged", NpyFile("<f8", "(3,)", Bytes(std::vector<double>{1, 2, 3}))),
                "column 'y' has 4 rows, column 'x' 3");
  ExpectRefused(folder("matrix", NpyFile("<f8", "(2, 2)", Bytes(std::vector<double>{1, 2, 3, 4}))),
                "shape (2, 2); a column is one-dimensional");
  ExpectRefused(folder("complex", NpyFile("<c16", "(1,)", std::string(16, '\0'))),
                "type '<c16' is not one repmon reads");
  ExpectRefused(folder("object", NpyFile("|O", "(1,)", std::string(8, '\0'))),
                "type '|O' is not one repmon reads");
  ExpectRefused(folder("notnpy", "x\n1\n"), "x.npy: is not a .npy file");
  const std::string nan = NpyFile("<f8", "(4,)", Bytes(std::vector<double>{1, std::nan(""), 3, 4}));
  const auto nan_table = [&] {
    std::filesystem::create_directories(scratch / "nan");
    scratch.Write("nan/y.npy", nan);
    return ReadTable((scratch / "nan").string(), {});
  };
  ExpectRefused([&] { nan_table().NumericColumn(0); },
                "nan: row 2: column 'y': a missing value (NaN)");
  EXPECT_TRUE(std::isnan(nan_table().NumericColumn(0, MissingCells::kNaN)(1)));
  std::filesystem::create_directories(scratch / "empty");
  ExpectRefused([&] { ReadTable((scratch / "empty").string(), {}); },
                "is a folder without .npy files");
}

// --- kinds repmon does not read, and what a message may echo --------------------------------

TEST(TableInput, ForeignBinaryFilesAreNamedAndNeverEchoed) {
  const Scratch scratch;
  const auto read = [&](const std::string& name, const std::string& bytes) {
    return [path = scratch.Write(name, bytes).string()] { ReadTable(path, {}); };
  };
  ExpectRefused(read("a.csv", std::string("PAR1\x15\x04\x15\x10", 8)),
                "is a Parquet file, which repmon does not read");
  ExpectRefused(read("b.xlsx", std::string("PK\x03\x04\x14\x00\x06\x00", 8)),
                "is a zip archive (xlsx");
  ExpectRefused(read("c.db", std::string("SQLite format 3\0\x10\x00", 18)),
                "is an SQLite database");
  ExpectRefused(read("d.bin", std::string("tau\0\x01\x02\x9b[31m", 10)),
                "is a binary file of a kind repmon does not read");
  // Text that is not printable UTF-8 is shown escaped.
  EXPECT_EQ(EchoText(std::string("a\x1b[31m\xff\xc3\xa9", 9)), "a\\x1b[31m\\xff\xc3\xa9");
  EXPECT_EQ(PrintableText(std::string("\xe2\x82", 2)), "\\xe2\\x82");  // a cut-off sequence
  EXPECT_EQ(PrintableText("\xed\xa0\x80"), "\\xed\\xa0\\x80");         // a surrogate
  EXPECT_EQ(EchoText(std::string(100, 'x')), std::string(77, 'x') + "...");
}

// --- the child process the HDF5 and MAT readers run in -------------------------------------

TEST(TableInput, AnIsolatedReadBringsBackItsColumnsItsErrorOrItsDeath) {
  const std::vector<TableColumn> columns = ReadIsolated("f", "test", [] {
    TableColumn numbers{"y", true, {1.5, -0.0, 1e300}, {}};
    TableColumn ids{"id", true, {1, 2, 3}, {"1", "2", "9007199254740993"}};
    TableColumn texts{"task", false, {}, {"a", "", std::string("b\0c", 3)}};
    return std::vector<TableColumn>{numbers, ids, texts};
  });
  ASSERT_EQ(columns.size(), 3u);
  EXPECT_EQ(columns[0].numbers, (std::vector<double>{1.5, -0.0, 1e300}));
  EXPECT_TRUE(std::signbit(columns[0].numbers[1]));
  EXPECT_EQ(columns[1].texts[2], "9007199254740993");
  EXPECT_FALSE(columns[2].numeric);
  EXPECT_EQ(columns[2].texts[2], std::string("b\0c", 3));
  try {
    ReadIsolated("f", "test", []() -> std::vector<TableColumn> {
      throw InputError("bad dataset", ErrorPlace::Pointer("log.h5", "/g/x"));
    });
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "log.h5: /g/x: bad dataset");
  }
  ExpectRefused(
      [] { ReadIsolated("log.h5", "HDF5", []() -> std::vector<TableColumn> { std::abort(); }); },
      "log.h5: the HDF5 library failed on this file (its reader was killed by signal 6");
  ExpectRefused(
      [] { ReadIsolated("log.mat", "matio", []() -> std::vector<TableColumn> { ::_exit(3); }); },
      "log.mat: the matio library failed on this file (its reader ended without an answer");
}

// A streamed column equals the same values sent whole (AppendInteger's exact texts too), in
// pieces that cross the pipe reader's buffer, beside whole columns; an error after a streamed
// column still comes back as the error, and a child that dies mid-column as the library's failure.
TEST(TableInput, AStreamedColumnEqualsTheSameValuesSentWhole) {
  const std::size_t count = 300000;  // 2.4 MB: more than the reader's buffer and its pieces
  std::vector<double> doubles(count);
  std::vector<std::int64_t> integers(count);
  for (std::size_t k = 0; k < count; ++k) {
    doubles[k] = std::ldexp(static_cast<double>(k) - 1e5, -7);
    integers[k] = static_cast<std::int64_t>(k) * 7 - 1000;
  }
  integers[count - 2] = (std::int64_t{1} << 53) + 1;  // its texts start here, then for every row
  TableColumn want_integers{"id", true, {}, {}};
  for (const std::int64_t v : integers) want_integers.AppendInteger(v);
  const std::vector<TableColumn> columns = ReadIsolatedStreamed("f", "test", [&](ColumnPipe& pipe) {
    pipe.BeginNumbers("y", ColumnPipe::Elements::kDoubles, count);
    pipe.Numbers(doubles.data(), 1000);
    pipe.Numbers(doubles.data() + 1000, count - 1000);
    pipe.Column(TableColumn{"task", false, {}, {"a", "b"}});
    pipe.BeginNumbers("id", ColumnPipe::Elements::kSigned, count);
    for (std::size_t k = 0; k < count; k += 70000) {
      pipe.Numbers(integers.data() + k, std::min<std::size_t>(70000, count - k));
    }
    const std::uint64_t big = ~std::uint64_t{0};
    pipe.BeginNumbers("u", ColumnPipe::Elements::kUnsigned, 1);
    pipe.Numbers(&big, 1);
  });
  ASSERT_EQ(columns.size(), 4u);
  EXPECT_EQ(columns[0].numbers, doubles);
  EXPECT_FALSE(columns[0].integers);
  EXPECT_EQ(columns[1].texts, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(columns[2].numbers, want_integers.numbers);
  EXPECT_EQ(columns[2].texts, want_integers.texts);
  EXPECT_EQ(columns[2].texts.size(), count);
  EXPECT_TRUE(columns[2].integers);
  EXPECT_EQ(columns[3].texts, (std::vector<std::string>{"18446744073709551615"}));
  ExpectRefused(
      [&] {
        ReadIsolatedStreamed("f", "test", [&](ColumnPipe& pipe) {
          pipe.BeginNumbers("y", ColumnPipe::Elements::kDoubles, 2);
          pipe.Numbers(doubles.data(), 2);
          throw InputError("bad dataset", ErrorPlace::Pointer("log.h5", "/g/x"));
        });
      },
      "log.h5: /g/x: bad dataset");
  ExpectRefused(
      [&] {
        ReadIsolatedStreamed("log.h5", "HDF5", [&](ColumnPipe& pipe) {
          pipe.BeginNumbers("y", ColumnPipe::Elements::kDoubles, count);
          pipe.Numbers(doubles.data(), 10);
          ::_exit(0);  // the pipe is not flushed: the column is cut off
        });
      },
      "log.h5: the HDF5 library failed on this file (its reader ended without an answer");
}

// Inputs on which the libraries themselves misbehaved when they ran in this process (found by
// the fuzz targets): a leak in libhdf5, a 4 GiB allocation in matio from a 400-byte header.
// Read in the child, they are refused like any corrupt file.
TEST(TableInput, FilesOnWhichTheLibrariesMisbehaveAreRefused) {
  const std::filesystem::path regressions =
      std::filesystem::path(repmon::testing::kSourceDir) / "tests/fuzz/regressions";
  for (const char* kind : {"hdf5", "mat"}) {
    for (const auto& entry : std::filesystem::directory_iterator(regressions / kind)) {
      SCOPED_TRACE(entry.path().string());
      if ((std::string(kind) == "hdf5" && !HaveHdf5()) ||
          (std::string(kind) == "mat" && !HaveMatio()))
        continue;
      EXPECT_THROW(ReadTable(entry.path().string(), {}), InputError);
    }
  }
}

#ifdef REPMON_HAVE_HDF5

// --- HDF5, written by the HDF5 library --------------------------------------------------------

void WriteDataset(hid_t group, const char* name, hid_t file_type, hid_t memory_type, hsize_t n,
                  const void* data) {
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t set =
      H5Dcreate2(group, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(set, 0);
  ASSERT_GE(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), 0);
  H5Dclose(set);
  H5Sclose(space);
}

void WriteHdf5(const std::filesystem::path& path, const Log& log) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t properties = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_link_creation_order(properties, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  const hid_t group = H5Gcreate2(file, "/runs", H5P_DEFAULT, properties, H5P_DEFAULT);
  const hsize_t n = log.y.size();
  WriteDataset(group, "execution", H5T_STD_I64LE, H5T_NATIVE_LLONG, n, log.execution.data());
  const hid_t text = H5Tcopy(H5T_C_S1);
  H5Tset_size(text, H5T_VARIABLE);
  std::vector<const char*> tasks;
  for (const std::string& task : log.task) tasks.push_back(task.c_str());
  WriteDataset(group, "task", text, text, n, tasks.data());
  WriteDataset(group, "y", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, log.y.data());
  WriteDataset(group, "speed", H5T_IEEE_F64BE, H5T_NATIVE_DOUBLE, n, log.speed.data());
  const hid_t sub = H5Gcreate2(group, "meta", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);  // ignored
  H5Gclose(sub);
  H5Tclose(text);
  H5Gclose(group);
  H5Pclose(properties);
  H5Fclose(file);
}

TEST(TableInput, Hdf5GroupReadsAsTheCsvFile) {
  const Scratch scratch;
  const Log log = MakeLog();
  WriteHdf5(scratch / "log.h5", log);
  const CsvTable csv = ReadTable(scratch.Write("log.csv", CsvOf(log)).string(), {});
  const CsvTable h5 = ReadTable((scratch / "log.h5").string() + ":/runs", {});
  EXPECT_EQ(h5.header, csv.header);  // creation order
  ExpectSameTable(h5, csv);
  ExpectRefused([&] { ReadTable((scratch / "log.h5").string(), {}); },
                "log.h5: /: the group holds no datasets");
  ExpectRefused([&] { ReadTable((scratch / "log.h5").string() + ":/nothing", {}); },
                "log.h5: /nothing: the file has no group of this name");
  ExpectRefused([&] { ReadTable((scratch / "log.h5").string() + ":/runs/y", {}); },
                "/runs/y: is not a group");
}

TEST(TableInput, BadHdf5FilesAreRefusedNamingTheDataset) {
  const Scratch scratch;
  const Log log = MakeLog();
  WriteHdf5(scratch / "log.h5", log);
  const std::string bytes = ReadInputFile(scratch / "log.h5", kMaxCsvFileBytes);
  const std::string cut = scratch.Write("cut.h5", bytes.substr(0, bytes.size() / 2)).string();
  ExpectRefused([&] { ReadTable(cut + ":/runs", {}); }, "cut.h5");
  // Ragged columns, a 2-D dataset, and a dataset of 10^9 elements (its storage never written).
  const hid_t file =
      H5Fcreate((scratch / "bad.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<double> three{1, 2, 3}, two{1, 2};
  for (const char* name : {"ragged", "matrix", "huge"})
    H5Gclose(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  WriteDataset(H5Gopen2(file, "ragged", H5P_DEFAULT), "a", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 3,
               three.data());
  WriteDataset(H5Gopen2(file, "ragged", H5P_DEFAULT), "b", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2,
               two.data());
  const hsize_t square[2] = {2, 2};
  const hid_t space2 = H5Screate_simple(2, square, nullptr);
  H5Dclose(H5Dcreate2(H5Gopen2(file, "matrix", H5P_DEFAULT), "m", H5T_IEEE_F64LE, space2,
                      H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  const hsize_t billion = 1000000000;
  const hid_t big = H5Screate_simple(1, &billion, nullptr);
  H5Dclose(H5Dcreate2(H5Gopen2(file, "huge", H5P_DEFAULT), "h", H5T_IEEE_F64LE, big, H5P_DEFAULT,
                      H5P_DEFAULT, H5P_DEFAULT));
  H5Fclose(file);  // the groups opened above are closed with the file
  const std::string bad = (scratch / "bad.h5").string();
  ExpectRefused([&] { ReadTable(bad + ":/ragged", {}); }, "column 'b' has 2 rows, column 'a' 3");
  ExpectRefused([&] { ReadTable(bad + ":/matrix", {}); },
                "bad.h5: /matrix/m: is a dataset of 2 dimensions");
  ExpectRefused([&] { ReadTable(bad + ":/huge", {}); },
                "the columns to read hold 1000000000 values, more than the 536870912");
}

#endif

#ifdef REPMON_HAVE_MATIO

// --- MAT v5 and v7.3, written by matio --------------------------------------------------------

matvar_t* Vector(enum matio_classes class_type, enum matio_types type, std::size_t n,
                 const void* data) {
  std::size_t dims[2] = {n, 1};
  return Mat_VarCreate(nullptr, class_type, type, 2, dims, const_cast<void*>(data), 0);
}

void WriteMat(const std::filesystem::path& path, enum mat_ft version, const Log& log) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(mat, nullptr);
  const char* fields[] = {"execution", "task", "y", "speed", nullptr};
  std::size_t one[2] = {1, 1};
  matvar_t* record = Mat_VarCreateStruct2("log", 2, one, fields);
  const std::size_t n = log.y.size();
  std::vector<std::int64_t> execution(log.execution.begin(), log.execution.end());
  Mat_VarSetStructFieldByName(record, "execution", 0,
                              Vector(MAT_C_INT64, MAT_T_INT64, n, execution.data()));
  std::vector<matvar_t*> cells;
  for (const std::string& task : log.task) {
    std::size_t dims[2] = {1, task.size()};
    cells.push_back(
        Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(task.data()), 0));
  }
  Mat_VarSetStructFieldByName(record, "task", 0, Vector(MAT_C_CELL, MAT_T_CELL, n, cells.data()));
  Mat_VarSetStructFieldByName(record, "y", 0, Vector(MAT_C_DOUBLE, MAT_T_DOUBLE, n, log.y.data()));
  Mat_VarSetStructFieldByName(record, "speed", 0,
                              Vector(MAT_C_DOUBLE, MAT_T_DOUBLE, n, log.speed.data()));
  ASSERT_EQ(Mat_VarWrite(mat, record,
                         version == MAT_FT_MAT5 ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE),
            0);
  Mat_VarFree(record);
  // A second variable: a matrix whose columns are y and speed.
  std::vector<double> both(log.y);
  both.insert(both.end(), log.speed.begin(), log.speed.end());
  std::size_t dims[2] = {n, 2};
  matvar_t* matrix = Mat_VarCreate("m", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, both.data(), 0);
  ASSERT_EQ(Mat_VarWrite(mat, matrix, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(matrix);
  const char* text = "not a table";
  std::size_t text_dims[2] = {1, std::strlen(text)};
  matvar_t* note =
      Mat_VarCreate("note", MAT_C_CHAR, MAT_T_UTF8, 2, text_dims, const_cast<char*>(text), 0);
  ASSERT_EQ(Mat_VarWrite(mat, note, MAT_COMPRESSION_NONE), 0);
  Mat_VarFree(note);
  Mat_Close(mat);
}

TEST(TableInput, MatStructsAndMatricesReadAsTheCsvFile) {
  const Scratch scratch;
  const Log log = MakeLog();
  const CsvTable csv = ReadTable(scratch.Write("log.csv", CsvOf(log)).string(), {});
  for (const auto& [name, version] :
       {std::pair{"v5.mat", MAT_FT_MAT5}, std::pair{"v73.mat", MAT_FT_MAT73}}) {
    SCOPED_TRACE(name);
    WriteMat(scratch / name, version, log);
    const std::string file = (scratch / name).string();
    const CsvTable table = ReadTable(file + ":log", {});
    EXPECT_EQ(table.header, csv.header);
    ExpectSameTable(table, csv);
    const CsvTable matrix = ReadTable(file + ":m", {});
    EXPECT_EQ(matrix.header, (std::vector<std::string>{"m_1", "m_2"}));
    EXPECT_EQ(matrix.TextColumn(0), csv.TextColumn(csv.ColumnIndex("y")));
    EXPECT_EQ(matrix.TextColumn(1), csv.TextColumn(csv.ColumnIndex("speed")));
    ExpectRefused([&] { ReadTable(file, {}); }, "holds 3 variables (log, m, note); name one as");
    ExpectRefused([&] { ReadTable(file + ":note", {}); }, ": note: is not numeric");
    ExpectRefused([&] { ReadTable(file + ":absent", {}); },
                  ": absent: the file has no variable of this name");
  }
}

TEST(TableInput, AMatFileWithoutVariablesIsRefusedSayingSo) {
  const Scratch scratch;
  const std::string file = (scratch / "empty.mat").string();
  mat_t* mat = Mat_CreateVer(file.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  Mat_Close(mat);
  ExpectRefused([&] { ReadTable(file, {}); }, "empty.mat: holds no variable that matio can read");
}

TEST(TableInput, CutMatFilesAreRefusedNamingTheFile) {
  const Scratch scratch;
  const Log log = MakeLog();
  for (const auto& [name, version] :
       {std::pair{"v5.mat", MAT_FT_MAT5}, std::pair{"v73.mat", MAT_FT_MAT73}}) {
    WriteMat(scratch / name, version, log);
    const std::string bytes = ReadInputFile(scratch / name, kMaxCsvFileBytes);
    // Cut inside the first variable, the struct.
    for (const std::size_t size : {std::size_t{300}, std::size_t{700}}) {
      SCOPED_TRACE(std::string(name) + " cut to " + std::to_string(size));
      const std::string cut =
          scratch.Write(std::string("cut-") + name, bytes.substr(0, size)).string();
      ExpectRefused([&] { ReadTable(cut + ":log", {}); }, "cut-");
    }
  }
}

// --- MAT files built by the format's description: byte orders, compression, declared sizes ---

/// Elements of a v5 file in either byte order (MathWorks, "MAT-File Format").
class MatBytes {
 public:
  explicit MatBytes(bool big_endian) : big_(big_endian) {}
  std::string Word(std::uint32_t value) const {
    std::string bytes(4, '\0');
    for (int i = 0; i < 4; ++i)
      bytes[static_cast<std::size_t>(big_ ? 3 - i : i)] = static_cast<char>(value >> (8 * i));
    return bytes;
  }
  std::string Tag(std::uint32_t type, std::uint32_t bytes) const {
    return Word(type) + Word(bytes);
  }
  std::string Element(std::uint32_t type, const std::string& body) const {
    return Tag(type, static_cast<std::uint32_t>(body.size())) + body +
           std::string((8 - body.size() % 8) % 8, '\0');
  }
  /// A small element: type and length in one word, the four data bytes after it.
  std::string Small(std::uint32_t type, const std::string& body) const {
    return Word(type | static_cast<std::uint32_t>(body.size()) << 16) + body +
           std::string(4 - body.size(), '\0');
  }
  /// An array's flags, dimensions and name, then `contents`.
  std::string ArrayHead(std::uint32_t array_class, const std::vector<std::int32_t>& dims,
                        const std::string& name) const {
    std::string dimensions;
    for (const std::int32_t d : dims) dimensions += Word(static_cast<std::uint32_t>(d));
    return Element(6, Word(array_class) + Word(0)) + Element(5, dimensions) + Element(1, name);
  }
  std::string Matrix(std::uint32_t array_class, const std::vector<std::int32_t>& dims,
                     const std::string& name, const std::string& contents) const {
    return Element(14, ArrayHead(array_class, dims, name) + contents);
  }
  std::string Doubles(const std::vector<double>& values) const {
    std::string bytes;
    for (const double v : values) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof bits);
      bytes += big_ ? Word(static_cast<std::uint32_t>(bits >> 32)) +
                          Word(static_cast<std::uint32_t>(bits))
                    : Word(static_cast<std::uint32_t>(bits)) +
                          Word(static_cast<std::uint32_t>(bits >> 32));
    }
    return Element(9, bytes);
  }
  /// `element` as a miCOMPRESSED element (zlib).
  std::string Compressed(const std::string& element) const {
    uLongf size = compressBound(static_cast<uLong>(element.size()));
    std::string packed(size, '\0');
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(packed.data()), &size,
                        reinterpret_cast<const Bytef*>(element.data()),
                        static_cast<uLong>(element.size()), 6),
              Z_OK);
    packed.resize(size);
    return Tag(15, static_cast<std::uint32_t>(size)) + packed;
  }
  /// The 128-byte header (text, no subsystem data, version 0x0100, the byte-order mark), then
  /// `elements`.
  std::string File(const std::string& elements) const {
    std::string header = "MATLAB 5.0 MAT-file, built by repmon's tests";
    header.resize(124, ' ');
    header += big_ ? std::string("\x01\x00MI", 4) : std::string("\x00\x01IM", 4);
    return header + elements;
  }

 private:
  bool big_;
};

TEST(TableInput, HandBuiltMatFilesOfEitherByteOrderReadPlainOrCompressed) {
  const Scratch scratch;
  for (const bool big : {false, true}) {
    const MatBytes mat(big);
    const std::string matrix = mat.Matrix(6, {3, 2}, "m", mat.Doubles({1, 2, 3, 4, 5, 6.5}));
    for (const bool compressed : {false, true}) {
      SCOPED_TRACE(std::string(big ? "big" : "little") + (compressed ? ", compressed" : ""));
      const std::string file =
          scratch.Write("m.mat", mat.File(compressed ? mat.Compressed(matrix) : matrix)).string();
      const CsvTable table = ReadTable(file + ":m", {});
      ASSERT_EQ(table.header, (std::vector<std::string>{"m_1", "m_2"}));
      EXPECT_EQ(table.NumericColumn(0), Eigen::Vector3d(1, 2, 3));
      EXPECT_EQ(table.NumericColumn(1), Eigen::Vector3d(4, 5, 6.5));
    }
  }
}

// Beside the table, variables of the kinds MATLAB files hold that are no table: an opaque object
// (a string: flags, name, "MCOS", class name, its data; no dimensions element), a sparse matrix
// whose flags allow more nonzeros than it stores, and a struct array without fields. The check
// passes over them; the table reads as alone.
TEST(TableInput, MatFilesWithObjectsAndSparseMatricesBesideTheTableRead) {
  const Scratch scratch;
  const MatBytes mat(false);
  const std::string opaque =
      mat.Element(14, mat.Element(6, mat.Word(17) + mat.Word(0)) + mat.Element(1, "s") +
                          mat.Element(1, "MCOS") + mat.Element(1, "string") +
                          mat.Matrix(13, {6, 1}, "", mat.Element(6, std::string(24, '\1'))));
  const std::string sparse = mat.Element(
      14, mat.Element(6, mat.Word(5) + mat.Word(10)) + mat.Element(5, mat.Word(3) + mat.Word(3)) +
              mat.Element(1, "sp") + mat.Element(5, "") + mat.Element(5, std::string(16, '\0')) +
              mat.Element(9, ""));
  const std::string empty =
      mat.Matrix(2, {0, 0}, "e", mat.Small(5, mat.Word(8)) + mat.Element(1, ""));
  const std::string matrix = mat.Matrix(6, {3, 2}, "m", mat.Doubles({1, 2, 3, 4, 5, 6.5}));
  for (const std::string& other : {opaque, sparse, empty}) {
    const std::string file = scratch.Write("mixed.mat", mat.File(other + matrix + other)).string();
    const CsvTable table = ReadTable(file + ":m", {});
    EXPECT_EQ(table.NumericColumn(1), Eigen::Vector3d(4, 5, 6.5));
  }
}

TEST(TableInput, MatFilesDeclaringMoreThanTheyHoldAreRefusedBeforeMatioReadsThem) {
  const Scratch scratch;
  const MatBytes mat(false);
  const auto refused = [&](const std::string& elements, const std::string& part) {
    const std::string file = scratch.Write("bad.mat", mat.File(elements)).string();
    ExpectRefused([&] { ReadTable(file, {}); }, "bad.mat: the variable at byte 128 " + part);
  };
  // Dimensions of 67 million elements over 96 bytes of data (a fuzzing find).
  refused(mat.Matrix(6, {33554438, 2}, "m", mat.Doubles(std::vector<double>(12, 1.0))),
          "('m') declares 33554438x2 elements, but its real part holds 96 bytes");
  // A compressed struct whose field names announce 200 000 fields that are not there.
  const std::string fields = mat.Tag(14, 4000000) + mat.ArrayHead(2, {1, 1}, "log") +
                             mat.Small(5, mat.Word(8)) + mat.Tag(1, 8 * 200000);
  refused(mat.Compressed(fields), "('log') is a struct of 200000 fields, more than 100000");
  refused(mat.Compressed(mat.Tag(14, 4000000) + mat.ArrayHead(2, {1, 1}, "log") +
                         mat.Small(5, mat.Word(8)) + mat.Tag(1, 8 * 3)),
          "('log') ends before its declared length");
  // A million cells in an element of no bytes; cells nested deeper than the walk goes.
  refused(mat.Matrix(1, {1000, 1000}, "c", ""), "('c') declares 1000000 cells in 0 bytes");
  std::string nested = mat.Matrix(6, {0, 0}, "", "");
  for (int depth = 0; depth <= kMaxMatNesting; ++depth)
    nested = mat.Matrix(1, {1, 1}, depth == kMaxMatNesting ? "c" : "", nested);
  refused(nested, "('c') nests arrays more than 32 deep");
  // An element longer than the file.
  refused(mat.Tag(14, 1000) + std::string(16, '\0'),
          "declares 1000 bytes, but the file holds 16 after its tag");
}

#endif

}  // namespace
}  // namespace repmon::experiments
