#include "undulate/io/hdf5_file.hpp"

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <type_traits>

#include "undulate/core/error.hpp"
#include "undulate/core/runtime_library.hpp"

namespace undulate::io {
namespace {

// HDF5's C API, loaded on first use (dlopen) rather than linked: the library and the two dozen it
// depends on (curl, TLS, Kerberos, LDAP) cost every undulate process about 470 page faults at
// start, more than half of its start-up (docs/performance.md ¹³); only tracker .h5 files need them.
// UNDULATE_HDF5_LIBRARY is the soname of the HDF5 the build found (src/undulate/io/CMakeLists.txt).
struct Hdf5Api {
  decltype(&H5Eset_auto2) set_error_printing;
  decltype(&H5Fopen) file_open;
  decltype(&H5Fclose) file_close;
  decltype(&H5Lexists) link_exists;
  decltype(&H5Dopen2) dataset_open;
  decltype(&H5Dclose) dataset_close;
  decltype(&H5Dget_type) dataset_type;
  decltype(&H5Dget_space) dataset_space;
  decltype(&H5Dget_storage_size) dataset_storage_size;
  decltype(&H5Dread) dataset_read;
  decltype(&H5Dvlen_reclaim) vlen_reclaim;
  decltype(&H5Sget_simple_extent_ndims) space_rank;
  decltype(&H5Sget_simple_extent_dims) space_dims;
  decltype(&H5Sclose) space_close;
  decltype(&H5Tget_class) type_class;
  decltype(&H5Tget_size) type_size;
  decltype(&H5Tis_variable_str) type_is_variable_string;
  decltype(&H5Tcopy) type_copy;
  decltype(&H5Tset_size) type_set_size;
  decltype(&H5Tclose) type_close;
  decltype(&H5open) open;
  // H5T_NATIVE_DOUBLE and H5T_C_S1 are variables that open() (re)initialises; read them, as the
  // macros do, after calling it.
  const hid_t* native_double_variable;
  const hid_t* c_string_variable;

  hid_t native_double() const { return open() >= 0 ? *native_double_variable : -1; }
  hid_t c_string() const { return open() >= 0 ? *c_string_variable : -1; }
};

// The loaded API, or InputError naming `path` (the file that needed it) when the library or one
// of its symbols cannot be found. Loaded once per process; a failed load is retried next call.
const Hdf5Api& hdf5(const std::string& path) {
  static std::mutex mutex;
  static Hdf5Api api;
  static bool loaded = false;
  const std::lock_guard lock(mutex);
  if (loaded) return api;
  std::string error;
  const auto library = RuntimeLibrary::open(UNDULATE_HDF5_LIBRARY, false, error);
  auto fail = [&](const std::string& what) {
    throw InputError(path + ": reading HDF5 needs " + UNDULATE_HDF5_LIBRARY +
                     " (Debian's libhdf5-dev, scripts/setup): " + what);
  };
  if (!library) fail(error);
  auto symbol = [&](auto& target, const char* name) {
    target = library->find<std::remove_reference_t<decltype(target)>>(name);
    if (target == nullptr) fail(std::string("no symbol ") + name);
  };
  // The library must be the major.minor release the headers describe (H5check_version() would
  // abort instead).
  decltype(&H5get_libversion) version = nullptr;
  symbol(version, "H5get_libversion");
  unsigned major = 0, minor = 0, release = 0;
  if (version(&major, &minor, &release) < 0 || major != H5_VERS_MAJOR || minor != H5_VERS_MINOR) {
    fail("it is HDF5 " + std::to_string(major) + "." + std::to_string(minor) + "." +
         std::to_string(release) + ", undulate was built for " + std::to_string(H5_VERS_MAJOR) +
         "." + std::to_string(H5_VERS_MINOR));
  }
  symbol(api.open, "H5open");
  symbol(api.set_error_printing, "H5Eset_auto2");
  symbol(api.file_open, "H5Fopen");
  symbol(api.file_close, "H5Fclose");
  symbol(api.link_exists, "H5Lexists");
  symbol(api.dataset_open, "H5Dopen2");
  symbol(api.dataset_close, "H5Dclose");
  symbol(api.dataset_type, "H5Dget_type");
  symbol(api.dataset_space, "H5Dget_space");
  symbol(api.dataset_storage_size, "H5Dget_storage_size");
  symbol(api.dataset_read, "H5Dread");
  symbol(api.vlen_reclaim, "H5Dvlen_reclaim");
  symbol(api.space_rank, "H5Sget_simple_extent_ndims");
  symbol(api.space_dims, "H5Sget_simple_extent_dims");
  symbol(api.space_close, "H5Sclose");
  symbol(api.type_class, "H5Tget_class");
  symbol(api.type_size, "H5Tget_size");
  symbol(api.type_is_variable_string, "H5Tis_variable_str");
  symbol(api.type_copy, "H5Tcopy");
  symbol(api.type_set_size, "H5Tset_size");
  symbol(api.type_close, "H5Tclose");
  // Where the program also links HDF5 (a test that writes files), its executable holds the type
  // variables' live copies (copy relocations), found first in the global scope; else the
  // library's own are.
  auto variable = [&](const char* name) {
    auto address = RuntimeLibrary::find_in_process<const hid_t*>(name);
    if (address == nullptr) address = library->find<const hid_t*>(name);
    if (address == nullptr) fail(std::string("no symbol ") + name);
    return address;
  };
  api.native_double_variable = variable("H5T_NATIVE_DOUBLE_g");
  api.c_string_variable = variable("H5T_C_S1_g");
  if (api.open() < 0) fail("H5open failed");
  loaded = true;
  return api;
}

// H5F_ACC_RDONLY's value: the macro also calls H5check_version() and H5open(), linked symbols.
constexpr unsigned kReadOnly = 0x0000u;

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

// A dataset's dimensions (none for a scalar), or InputError naming file and dataset.
std::vector<hsize_t> extent(const Hdf5Api& api, hid_t space, const std::string& path,
                            const std::string& name) {
  const int rank = api.space_rank(space);
  if (rank < 0) throw InputError(path + ": dataset " + name + ": cannot read its shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) api.space_dims(space, dims.data(), nullptr);
  return dims;
}

// Checks a dataset's declared size before it is read: InputError naming file and dataset.
std::size_t checked_count(const Hdf5Api& api, hid_t dataset, const std::vector<hsize_t>& dims,
                          std::size_t element_bytes, const std::string& path,
                          const std::string& name) {
  double count = 1.0;
  for (auto d : dims) count *= static_cast<double>(d);
  const double declared = count * static_cast<double>(std::max<std::size_t>(element_bytes, 1));
  const double stored = static_cast<double>(api.dataset_storage_size(dataset));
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
  const Hdf5Api& api = hdf5(path);
  // HDF5's own error printing silenced (its error stacks are per thread in Debian's thread-safe
  // build, so on every call): failures become InputError naming file and dataset.
  api.set_error_printing(H5E_DEFAULT, nullptr, nullptr);
  id_ = api.file_open(path.c_str(), kReadOnly, H5P_DEFAULT);
  if (id_ < 0) throw InputError(path + ": cannot open as HDF5");
}

Hdf5File::~Hdf5File() {
  hdf5(path_).file_close(static_cast<hid_t>(id_));
}

bool Hdf5File::has(const std::string& dataset) const {
  const Hdf5Api& api = hdf5(path_);
  // Check each path component, as H5Lexists requires.
  std::size_t start = 1;
  while (true) {
    const auto slash = dataset.find('/', start);
    const std::string prefix = dataset.substr(0, slash);
    if (api.link_exists(static_cast<hid_t>(id_), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

std::vector<double> Hdf5File::read_numbers(const std::string& dataset,
                                           std::vector<std::size_t>& dims) const {
  const Hdf5Api& api = hdf5(path_);
  Handle ds{api.dataset_open(static_cast<hid_t>(id_), dataset.c_str(), H5P_DEFAULT),
            api.dataset_close};
  if (ds.id < 0) throw InputError(path_ + ": missing dataset " + dataset);
  Handle type{api.dataset_type(ds.id), api.type_close};
  const H5T_class_t type_class = api.type_class(type.id);
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER) {
    throw InputError(path_ + ": dataset " + dataset + " is not numeric");
  }
  Handle space{api.dataset_space(ds.id), api.space_close};
  const std::vector<hsize_t> shape = extent(api, space.id, path_, dataset);
  const std::size_t count = checked_count(api, ds.id, shape, sizeof(double), path_, dataset);
  dims.assign(shape.begin(), shape.end());
  std::vector<double> values(count);
  if (count > 0 && api.dataset_read(ds.id, api.native_double(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                    values.data()) < 0) {
    throw InputError(path_ + ": cannot read dataset " + dataset);
  }
  return values;
}

std::vector<std::string> Hdf5File::read_strings(const std::string& dataset) const {
  const Hdf5Api& api = hdf5(path_);
  Handle ds{api.dataset_open(static_cast<hid_t>(id_), dataset.c_str(), H5P_DEFAULT),
            api.dataset_close};
  if (ds.id < 0) throw InputError(path_ + ": missing dataset " + dataset);
  Handle type{api.dataset_type(ds.id), api.type_close};
  if (api.type_class(type.id) != H5T_STRING) {
    throw InputError(path_ + ": dataset " + dataset + " does not hold strings");
  }
  Handle space{api.dataset_space(ds.id), api.space_close};
  const bool variable = api.type_is_variable_string(type.id) > 0;
  const std::size_t size = api.type_size(type.id);
  const std::size_t count = checked_count(api, ds.id, extent(api, space.id, path_, dataset),
                                          variable ? 8 : size, path_, dataset);
  std::vector<std::string> out;
  if (variable) {
    Handle memory{api.type_copy(api.c_string()), api.type_close};
    api.type_set_size(memory.id, H5T_VARIABLE);
    std::vector<char*> raw(count, nullptr);
    if (api.dataset_read(ds.id, memory.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
      throw InputError(path_ + ": cannot read dataset " + dataset);
    }
    for (char* s : raw) out.emplace_back(s != nullptr ? s : "");
    api.vlen_reclaim(memory.id, space.id, H5P_DEFAULT, raw.data());
    return out;
  }
  std::vector<char> raw(count * size + 1, '\0');
  if (api.dataset_read(ds.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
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
