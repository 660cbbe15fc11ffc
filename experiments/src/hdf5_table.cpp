// An HDF5 group of equal-length 1-D datasets as a table, through the HDF5 C library. The
// library's own error printing is switched off: its failures become one InputError naming the
// file and the dataset.

#include "repmon/error.hpp"
#include "repmon/experiments/isolated_read.hpp"
#include "repmon/experiments/table_input.hpp"
#include "table_columns.hpp"

#ifdef REPMON_HAVE_HDF5
#include <hdf5.h>

#include <cstring>
#include <mutex>
#endif

namespace repmon::experiments {

#ifndef REPMON_HAVE_HDF5

bool HaveHdf5() {
  return false;
}

CsvTable ReadHdf5Table(const std::filesystem::path& file, const std::string&,
                       const CsvReadOptions&) {
  throw InputError("is an HDF5 file, and this repmon was built without HDF5 (libhdf5-dev; README)",
                   ErrorPlace::File(file.string()));
}

#else

bool HaveHdf5() {
  return true;
}

namespace {

/// An HDF5 identifier closed by its own close function when it goes.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// The HDF5 library is not thread-safe in Debian's serial build: one reader at a time.
std::mutex& LibraryMutex() {
  static std::mutex mutex;
  return mutex;
}

herr_t CollectMember(hid_t, const char* name, const H5L_info_t*, void* data) {
  auto* names = static_cast<std::vector<std::string>*>(data);
  names->emplace_back(name);
  return names->size() > kMaxTableColumns ? 1 : 0;
}

/// The group's members, in creation order when it tracks it, otherwise by name.
std::vector<std::string> MemberNames(hid_t group, const ErrorPlace& place) {
  H5_index_t index = H5_INDEX_NAME;
  const Handle properties(H5Gget_create_plist(group), H5Pclose);
  unsigned order = 0;
  if (properties.ok() && H5Pget_link_creation_order(properties.get(), &order) >= 0 &&
      (order & H5P_CRT_ORDER_TRACKED) != 0) {
    index = H5_INDEX_CRT_ORDER;
  }
  std::vector<std::string> names;
  hsize_t at = 0;
  const herr_t status = H5Literate(group, index, H5_ITER_INC, &at, CollectMember, &names);
  if (status < 0) throw InputError("cannot list the group's members (a corrupt file?)", place);
  if (status > 0) {
    throw InputError(
        "the group has more than " + std::to_string(kMaxTableColumns) + " members (docs/limits.md)",
        place);
  }
  return names;
}

/// Whether `name` in `group` is a dataset (a subgroup, a named type or a broken link is not).
bool IsDataset(hid_t group, const std::string& name) {
  if (H5Lexists(group, name.c_str(), H5P_DEFAULT) <= 0) return false;
  H5O_info_t info{};
  if (H5Oget_info_by_name(group, name.c_str(), &info, H5P_DEFAULT) < 0) return false;
  return info.type == H5O_TYPE_DATASET;
}

/// The dataset's element count; InputError unless it is one-dimensional.
std::uint64_t DatasetLength(hid_t dataset, const ErrorPlace& place) {
  const Handle space(H5Dget_space(dataset), H5Sclose);
  if (!space.ok()) throw InputError("cannot read the dataset's shape", place);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 1) {
    throw InputError(
        "is a dataset of " + std::to_string(rank) + " dimensions; a column is a 1-D dataset",
        place);
  }
  hsize_t length = 0;
  if (H5Sget_simple_extent_dims(space.get(), &length, nullptr) < 0)
    throw InputError("cannot read the dataset's shape", place);
  return length;
}

/// Sends the dataset's numbers down `pipe` in pieces of a hyperslab each (integers as such, their
/// exact text kept by the parent), so that no copy of the whole column is made here.
void StreamNumbers(hid_t dataset, hid_t type, const std::string& name, std::uint64_t length,
                   ColumnPipe& pipe, const ErrorPlace& place) {
  using Elements = ColumnPipe::Elements;
  const bool integer = H5Tget_class(type) == H5T_INTEGER;
  const Elements elements = !integer                            ? Elements::kDoubles
                            : H5Tget_sign(type) != H5T_SGN_NONE ? Elements::kSigned
                                                                : Elements::kUnsigned;
  const hid_t memory_type = elements == Elements::kDoubles  ? H5T_NATIVE_DOUBLE
                            : elements == Elements::kSigned ? H5T_NATIVE_INT64
                                                            : H5T_NATIVE_UINT64;
  const Handle file_space(H5Dget_space(dataset), H5Sclose);
  if (!file_space.ok()) throw InputError("cannot read the dataset's shape", place);
  pipe.BeginNumbers(name, elements, length);
  constexpr hsize_t kPiece = 65536;
  std::vector<std::uint64_t> piece(static_cast<std::size_t>(std::min<hsize_t>(kPiece, length)));
  for (hsize_t from = 0; from < length; from += kPiece) {
    const hsize_t count = std::min(kPiece, length - from);
    const Handle memory_space(H5Screate_simple(1, &count, nullptr), H5Sclose);
    if (!memory_space.ok() ||
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &from, nullptr, &count, nullptr) <
            0 ||
        H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT,
                piece.data()) < 0) {
      throw InputError("cannot read the dataset's values (a corrupt file?)", place);
    }
    pipe.Numbers(piece.data(), static_cast<std::size_t>(count));
  }
}

void ReadTexts(hid_t dataset, hid_t type, std::uint64_t length, TableColumn& column,
               const ErrorPlace& place) {
  column.numeric = false;
  column.texts.resize(length);
  const Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
  if (H5Tis_variable_str(type) > 0) {
    H5Tset_size(memory.get(), H5T_VARIABLE);
    std::vector<char*> strings(length, nullptr);
    if (H5Dread(dataset, memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, strings.data()) < 0) {
      throw InputError("cannot read the dataset's strings (a corrupt file?)", place);
    }
    for (std::uint64_t i = 0; i < length; ++i)
      column.texts[i] = strings[i] == nullptr ? "" : strings[i];
    const Handle space(H5Dget_space(dataset), H5Sclose);
    H5Dvlen_reclaim(memory.get(), space.get(), H5P_DEFAULT, strings.data());
    return;
  }
  const std::size_t size = H5Tget_size(type);
  if (size == 0 || size > 65536)
    throw InputError("a string dataset of " + std::to_string(size) + " bytes an element", place);
  CheckTableValues(length * ((size + 7) / 8), place.file);
  H5Tset_size(memory.get(), size);
  // Null-padded in memory: a null-terminated type of the file's size would drop a full string's
  // last character to make room for its terminator.
  H5Tset_strpad(memory.get(), H5T_STR_NULLPAD);
  std::vector<char> bytes(length * size);
  if (H5Dread(dataset, memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0) {
    throw InputError("cannot read the dataset's strings (a corrupt file?)", place);
  }
  for (std::uint64_t i = 0; i < length; ++i) {
    const char* item = bytes.data() + i * size;
    column.texts[i].assign(item, strnlen(item, size));
    while (!column.texts[i].empty() && column.texts[i].back() == ' ') column.texts[i].pop_back();
  }
}

/// Whether a numeric type is one of the standard layouts: an integer filling its 1, 2, 4 or 8
/// bytes, or an IEEE binary32 or binary64. HDF5 converts any layout a file describes, and its
/// conversion of a corrupt description reads out of bounds (found by fuzzing 1.10.8:
/// H5T__bit_copy); a log's columns use the standard ones.
bool IsStandardNumber(hid_t type) {
  const std::size_t size = H5Tget_size(type);
  const std::size_t precision = H5Tget_precision(type);
  if (H5Tget_offset(type) != 0 || precision != 8 * size) return false;
  if (H5Tget_class(type) == H5T_INTEGER) return size == 1 || size == 2 || size == 4 || size == 8;
  std::size_t sign = 0, exponent_at = 0, exponent_bits = 0, mantissa_at = 0, mantissa_bits = 0;
  if (H5Tget_fields(type, &sign, &exponent_at, &exponent_bits, &mantissa_at, &mantissa_bits) < 0) {
    return false;
  }
  const std::size_t bias = H5Tget_ebias(type);
  if (size == 4) {
    return sign == 31 && exponent_at == 23 && exponent_bits == 8 && mantissa_at == 0 &&
           mantissa_bits == 23 && bias == 127;
  }
  return size == 8 && sign == 63 && exponent_at == 52 && exponent_bits == 11 && mantissa_at == 0 &&
         mantissa_bits == 52 && bias == 1023;
}

/// Sends the dataset down `pipe`: numbers in pieces, strings as a whole column.
void SendDataset(hid_t group, const std::string& name, const std::string& where,
                 std::uintmax_t& values, const std::string& source, ColumnPipe& pipe) {
  const ErrorPlace place = ErrorPlace::Pointer(source, where);
  const Handle dataset(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) throw InputError("cannot open the dataset (a corrupt file?)", place);
  const std::uint64_t length = DatasetLength(dataset.get(), place);
  values += length;
  CheckTableValues(values, source);
  const Handle type(H5Dget_type(dataset.get()), H5Tclose);
  switch (H5Tget_class(type.get())) {
    case H5T_INTEGER:
    case H5T_FLOAT:
      if (!IsStandardNumber(type.get())) {
        throw InputError(
            "is a dataset of numbers in a layout repmon does not read (integers of 1, "
            "2, 4 or 8 bytes and IEEE floats of 4 or 8 are read; a corrupt file?)",
            place);
      }
      StreamNumbers(dataset.get(), type.get(), name, length, pipe, place);
      break;
    case H5T_STRING: {
      TableColumn column;
      column.name = name;
      ReadTexts(dataset.get(), type.get(), length, column, place);
      pipe.Column(column);
      break;
    }
    default:
      throw InputError(
          "is a dataset of a type repmon does not read (integers, floats and strings are read)",
          place);
  }
}

/// Sends the chosen columns down `pipe` (ReadHdf5Table runs this in a child).
void SendHdf5Columns(const std::filesystem::path& file, const std::string& path,
                     const CsvReadOptions& options, ColumnPipe& pipe) {
  const std::lock_guard<std::mutex> lock(LibraryMutex());
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become InputErrors, not printed stacks
  const std::string source = file.string();
  const Handle handle(H5Fopen(source.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!handle.ok())
    throw InputError("cannot open the HDF5 file (a corrupt or cut-off file?)",
                     ErrorPlace::File(source));
  const ErrorPlace group_place = ErrorPlace::Pointer(source, path);
  if (path != "/" && H5Lexists(handle.get(), path.c_str(), H5P_DEFAULT) <= 0) {
    throw InputError("the file has no group of this name", group_place);
  }
  const Handle group(H5Gopen2(handle.get(), path.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.ok())
    throw InputError("is not a group (name the group that holds the column datasets)", group_place);
  std::vector<std::string> names;
  for (std::string& name : MemberNames(group.get(), group_place)) {
    if (IsDataset(group.get(), name)) names.push_back(std::move(name));
  }
  if (names.empty())
    throw InputError(
        "the group holds no datasets (a table is a group of 1-D datasets, one per column)",
        group_place);
  const std::string table_source = source + ":" + path;
  std::uintmax_t values = 0;
  for (const std::size_t k : ChosenColumns(names, options, table_source)) {
    const std::string where = (path == "/" ? "" : path) + "/" + names[k];
    SendDataset(group.get(), names[k], where, values, source, pipe);
  }
}

}  // namespace

CsvTable ReadHdf5Table(const std::filesystem::path& file, const std::string& group_name,
                       const CsvReadOptions& options) {
  const std::string path = group_name.empty() ? "/" : group_name;
  std::vector<TableColumn> columns = ReadIsolatedStreamed(
      file.string(), "HDF5", [&](ColumnPipe& pipe) { SendHdf5Columns(file, path, options, pipe); });
  return TableFromColumns(file.string() + ":" + path, std::move(columns), options);
}

#endif

}  // namespace repmon::experiments
