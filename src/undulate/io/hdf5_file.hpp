#pragma once

#include <string>
#include <vector>

namespace undulate::io {

/// A read-only HDF5 file (RAII over the C API) with the few reads the trackers' files need.
/// Errors are InputError naming the file and the dataset; HDF5's own error printing is silenced.
class Hdf5File {
 public:
  explicit Hdf5File(const std::string& path);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  bool has(const std::string& dataset) const;
  /// Any numeric dataset as doubles in C (row-major) order, with its dimensions.
  std::vector<double> read_numbers(const std::string& dataset,
                                   std::vector<std::size_t>& dims) const;
  /// A 1-D array of fixed- or variable-length strings.
  std::vector<std::string> read_strings(const std::string& dataset) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  long long id_;
};

/// True when the file starts with the HDF5 signature.
bool is_hdf5(const std::string& path);

}  // namespace undulate::io
