#include "undulate/io/hdf5_file.hpp"

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

// Closes an HDF5 identifier with the matching function when it goes out of scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// The most values one dataset may make undulate allocate (1 GiB of doubles), and how much larger
// than its stored bytes a dataset may declare itself (compression of NaN-filled frames is high,
// but a file that declares 10^7 frames and stores none is refused before anything is allocated).
constexpr double kMaxValues = 134217728.0;
constexpr double kMaxDeclaredPerStored = 4096.0;
constexpr double kFreeBytes = 64.0 * 1024 * 1024;

// Checks a dataset's declared size before it is read: InputError naming file and dataset.
std::size_t checked_count(hid_t dataset, hid_t space, std::size_t element_bytes,
                          const std::string& path, const std::string& name) {
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) throw InputError(path + ": dataset " + name + ": cannot read its shape");
  std::vector<hsize_t> extent(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, extent.data(), nullptr);
  double count = 1.0;
  for (auto d : extent) count *= static_cast<double>(d);
  const double declared = count * static_cast<double>(std::max<std::size_t>(element_bytes, 1));
  const double stored = static_cast<double>(H5Dget_storage_size(dataset));
  if (count > kMaxValues ||
      (declared > kFreeBytes && declared > kMaxDeclaredPerStored * std::max(stored, 1.0))) {
    throw InputError(path + ": dataset " + name + ": declares " + std::to_string(count) +
                     " values (" + std::to_string(static_cast<long long>(declared)) +
                     " bytes) but stores " + std::to_string(static_cast<long long>(stored)) +
                     " bytes; refusing a size the file does not justify");
  }
  return static_cast<std::size_t>(count);
}

}  // namespace

bool is_hdf5(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return false;
  std::ifstream in(path, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  return in.gcount() == 8 && std::string(signature, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

Hdf5File::Hdf5File(const std::string& path) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0) throw InputError(path + ": cannot open as HDF5");
}

Hdf5File::~Hdf5File() {
  H5Fclose(static_cast<hid_t>(id_));
}

bool Hdf5File::has(const std::string& dataset) const {
  // Check each path component, as H5Lexists requires.
  std::size_t start = 1;
  while (true) {
    const auto slash = dataset.find('/', start);
    const std::string prefix = dataset.substr(0, slash);
    if (H5Lexists(static_cast<hid_t>(id_), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

std::vector<double> Hdf5File::read_numbers(const std::string& dataset,
                                           std::vector<std::size_t>& dims) const {
  Handle ds{H5Dopen2(static_cast<hid_t>(id_), dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw InputError(path_ + ": missing dataset " + dataset);
  Handle type{H5Dget_type(ds.id), H5Tclose};
  const H5T_class_t type_class = H5Tget_class(type.id);
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER) {
    throw InputError(path_ + ": dataset " + dataset + " is not numeric");
  }
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const std::size_t count = checked_count(ds.id, space.id, sizeof(double), path_, dataset);
  const int rank = H5Sget_simple_extent_ndims(space.id);
  std::vector<hsize_t> extent(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id, extent.data(), nullptr);
  dims.assign(extent.begin(), extent.end());
  std::vector<double> values(count);
  if (count > 0 &&
      H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    throw InputError(path_ + ": cannot read dataset " + dataset);
  }
  return values;
}

std::vector<std::string> Hdf5File::read_strings(const std::string& dataset) const {
  Handle ds{H5Dopen2(static_cast<hid_t>(id_), dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) throw InputError(path_ + ": missing dataset " + dataset);
  Handle type{H5Dget_type(ds.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) {
    throw InputError(path_ + ": dataset " + dataset + " does not hold strings");
  }
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const bool variable = H5Tis_variable_str(type.id) > 0;
  const std::size_t count =
      checked_count(ds.id, space.id, variable ? 8 : H5Tget_size(type.id), path_, dataset);
  std::vector<std::string> out;
  if (variable) {
    Handle memory{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(memory.id, H5T_VARIABLE);
    std::vector<char*> raw(count, nullptr);
    if (H5Dread(ds.id, memory.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
      throw InputError(path_ + ": cannot read dataset " + dataset);
    }
    for (char* s : raw) out.emplace_back(s != nullptr ? s : "");
    H5Dvlen_reclaim(memory.id, space.id, H5P_DEFAULT, raw.data());
    return out;
  }
  const std::size_t size = H5Tget_size(type.id);
  std::vector<char> raw(count * size + 1, '\0');
  if (H5Dread(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
    throw InputError(path_ + ": cannot read dataset " + dataset);
  }
  for (std::size_t i = 0; i < count; ++i) {
    std::string s(raw.data() + i * size, size);
    s.erase(s.find_last_not_of(std::string("\0 ", 2)) + 1);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace undulate::io
