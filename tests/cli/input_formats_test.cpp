// One simulated log stored in every form repmon reads (CSV, gzip and zstd CSV, HDF5, MAT v5 and
// v7.3, a folder of .npy columns) gives byte-identical monitor output. The copies are written
// with each format's own library (zlib, zstd, HDF5, matio) from the CSV's values, and the npy
// folder by `repmon simulate --format npy` from the same config and seed.

#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "gzip_file.hpp"
#include "process.hpp"
#include "repmon/experiments/csv.hpp"
#include "repmon/experiments/file_io.hpp"
#include "test_paths.hpp"

#ifdef REPMON_HAVE_HDF5
#include <hdf5.h>
#endif
#ifdef REPMON_HAVE_MATIO
#include <matio.h>
#endif

namespace repmon::testing {
namespace {

using experiments::CsvTable;

std::string ReadBytes(const std::filesystem::path& path) {
  return experiments::ReadInputFile(path, experiments::kMaxCsvFileBytes);
}

void WriteZstd(const std::filesystem::path& path, const std::string& text) {
  std::string frame(ZSTD_compressBound(text.size()), '\0');
  const std::size_t size = ZSTD_compress(frame.data(), frame.size(), text.data(), text.size(), 3);
  ASSERT_EQ(ZSTD_isError(size), 0U);
  std::ofstream(path, std::ios::binary).write(frame.data(), static_cast<std::streamsize>(size));
}

bool IsText(const CsvTable& table, std::size_t c) {
  return c == table.ColumnIndex("task");
}

#ifdef REPMON_HAVE_HDF5
void WriteHdf5(const std::filesystem::path& path, const CsvTable& table) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t group = H5Gcreate2(file, "/log", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = table.RowCount();
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t text = H5Tcopy(H5T_C_S1);
  H5Tset_size(text, H5T_VARIABLE);
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    const bool is_text = IsText(table, c);
    const hid_t set = H5Dcreate2(group, table.header[c].c_str(), is_text ? text : H5T_IEEE_F64LE,
                                 space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::vector<std::string> cells = table.TextColumn(c);
    std::vector<const char*> pointers;
    for (const std::string& cell : cells) pointers.push_back(cell.c_str());
    const Eigen::VectorXd values = is_text ? Eigen::VectorXd() : table.NumericColumn(c);
    ASSERT_GE(H5Dwrite(set, is_text ? text : H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       is_text ? static_cast<const void*>(pointers.data()) : values.data()),
              0);
    H5Dclose(set);
  }
  H5Tclose(text);
  H5Sclose(space);
  H5Gclose(group);
  H5Fclose(file);
}
#endif

#ifdef REPMON_HAVE_MATIO
void WriteMat(const std::filesystem::path& path, enum mat_ft version, const CsvTable& table) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(mat, nullptr);
  std::vector<const char*> fields;
  for (const std::string& name : table.header) fields.push_back(name.c_str());
  fields.push_back(nullptr);
  std::size_t one[2] = {1, 1};
  matvar_t* record = Mat_VarCreateStruct2("log", 2, one, fields.data());
  std::size_t dims[2] = {table.RowCount(), 1};
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    matvar_t* field = nullptr;
    if (IsText(table, c)) {
      // A char matrix, a row per string padded with spaces, as MATLAB's char() makes it (a cell
      // array of strings is read too, but through matio one HDF5 object per cell in v7.3).
      const std::vector<std::string> cells = table.TextColumn(c);
      std::size_t width = 0;
      for (const std::string& cell : cells) width = std::max(width, cell.size());
      std::string chars(cells.size() * width, ' ');
      for (std::size_t r = 0; r < cells.size(); ++r) {
        for (std::size_t k = 0; k < cells[r].size(); ++k) chars[r + k * cells.size()] = cells[r][k];
      }
      std::size_t size[2] = {cells.size(), width};
      field = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, size, chars.data(), 0);
    } else {
      const Eigen::VectorXd values = table.NumericColumn(c);
      field = Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                            const_cast<double*>(values.data()), 0);
    }
    Mat_VarSetStructFieldByIndex(record, c, 0, field);
  }
  ASSERT_EQ(Mat_VarWrite(mat, record,
                         version == MAT_FT_MAT5 ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE),
            0);
  Mat_VarFree(record);
  Mat_Close(mat);
}
#endif

TEST(InputFormats, EveryFormOfOneLogGivesTheSameMonitorOutput) {
  const ScratchDir dir("input_formats");
  const std::string config = dir.Write("sim.json", R"({
    "tasks": [")" + std::string(kSourceDir) + R"(/configs/tasks/pick-and-place.json",
              ")" + std::string(kSourceDir) + R"(/configs/tasks/stop-and-go.json"],
    "executions": 10, "seed": 7, "output_rate": 200,
    "temperature": {"mode": "fixed", "value": 30}, "wear": {"mode": "fixed", "value": 0}})")
                                 .string();
  const std::string columns = "execution,task,temperature,tau1,dphi1";
  for (const std::string format : {"csv", "npy"}) {
    const ProcessResult r = RunRepmon({"simulate", config, "--out", (dir / format).string(),
                                       "--format", format, "--columns", columns});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto csv = dir / "csv" / "executions.csv";
  const std::string text = ReadBytes(csv);
  const CsvTable table = experiments::ReadCsv(csv);
  std::vector<std::string> inputs = {csv.string(), (dir / "npy").string()};
  WriteGzip(dir / "log.csv.gz", text);
  WriteZstd(dir / "log.zst", text);
  inputs.push_back((dir / "log.csv.gz").string());
  inputs.push_back((dir / "log.zst").string());
#ifdef REPMON_HAVE_HDF5
  WriteHdf5(dir / "log.h5", table);
  inputs.push_back((dir / "log.h5").string() + ":/log");
#endif
#ifdef REPMON_HAVE_MATIO
  WriteMat(dir / "v5.mat", MAT_FT_MAT5, table);
  WriteMat(dir / "v73.mat", MAT_FT_MAT73, table);
  inputs.push_back((dir / "v5.mat").string());  // its only variable
  inputs.push_back((dir / "v73.mat").string() + ":log");
#endif
  std::string expected;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    SCOPED_TRACE(inputs[k]);
    const auto out = dir / ("out" + std::to_string(k) + ".csv");
    const ProcessResult r = RunRepmon(
        {"monitor", "--input", inputs[k], "--value-column", "tau1", "--group-column", "execution",
         "--speed-column", "dphi1", "--task-column", "task", "--nominal", "3", "--threshold", "0.5",
         "--keep", "temperature,task", "--output", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string output = ReadBytes(out);
    if (k == 0) expected = output;
    EXPECT_EQ(output, expected);
  }
  EXPECT_GE(inputs.size(), 4u);
  // One task's rows go through in blocks (CSV and npy read block by block, the others whole):
  // blocks of 37 rows give the bytes of one block of every row, in every format.
  const std::string task = std::string(table.Cell(0, table.ColumnIndex("task")));
  std::string whole;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    for (const std::string block_rows : {"37", "100000000"}) {
      SCOPED_TRACE(inputs[k] + " in blocks of " + block_rows);
      const ProcessResult r = RunRepmon(
          {"monitor", "--input", inputs[k], "--value-column", "tau1", "--group-column", "execution",
           "--speed-column", "dphi1", "--where", "task=" + task, "--nominal", "3", "--threshold",
           "0.5", "--keep", "temperature", "--block-rows", block_rows});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      if (whole.empty()) whole = r.out;
      EXPECT_EQ(r.out, whole);
    }
  }
  EXPECT_GE(std::count(whole.begin(), whole.end(), '\n'), 1 + 3);  // the header, 3 nominal
}

TEST(InputFormats, ABinaryFileOfAnotherKindIsNamedWithoutItsBytes) {
  const ScratchDir dir("input_formats_foreign");
  const auto parquet = dir.Write("log.csv", std::string("PAR1\x1b[2J\x15\x04", 10));
  const ProcessResult r =
      RunRepmon({"monitor", "--input", parquet.string(), "--value-column", "tau1", "--group-column",
                 "execution", "--threshold", "1", "--output", (dir / "o.csv").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("log.csv: is a Parquet file, which repmon does not read"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv"));
  // A CSV whose header holds control bytes: the message shows them escaped.
  const auto odd = dir.Write("odd.csv", "a\x1b[31m,b\n1,2\n");
  const ProcessResult e =
      RunRepmon({"monitor", "--input", odd.string(), "--value-column", "tau1", "--group-column",
                 "b", "--threshold", "1", "--output", (dir / "o.csv").string()});
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("a\\x1b[31m"), std::string::npos) << e.err;
  EXPECT_EQ(e.err.find('\x1b'), std::string::npos);
}

}  // namespace
}  // namespace repmon::testing
