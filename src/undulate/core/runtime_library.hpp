#pragma once

#include <optional>
#include <string>

namespace undulate {

/// A shared library opened when first needed (dlopen) rather than linked: each library an
/// executable links costs every process about 1 ms of its start (docs/performance.md ¹⁵), so
/// those only some commands need (HDF5, NLopt, libmvec, the MPI plugin) are opened by them.
/// Never closed: its functions may be called until the process ends.
class RuntimeLibrary {
 public:
  /// Opens `file` (a soname or a path), resolving all its symbols now; with `global`, its
  /// symbols also resolve those of libraries loaded after it (OpenMPI's components need that).
  /// Empty, with the loader's reason in `error`, when it cannot be opened.
  static std::optional<RuntimeLibrary> open(const std::string& file, bool global,
                                            std::string& error);

  /// The address of symbol `name` as T (a pointer to a function or to data), or null.
  template <class T>
  T find(const char* name) const {
    return reinterpret_cast<T>(address(handle_, name));
  }
  /// The same in the process's global scope, the executable first (where a program also links
  /// the library, its copies of the library's variables live there).
  template <class T>
  static T find_in_process(const char* name) {
    return reinterpret_cast<T>(address(nullptr, name));
  }

 private:
  explicit RuntimeLibrary(void* handle) : handle_(handle) {}
  // dlsym; a null handle stands for the global scope.
  static void* address(void* handle, const char* name);

  void* handle_;
};

}  // namespace undulate
