#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace undulate::tests {

/// A folder of this test process's own under the system's temporary directory, made on first
/// use (mkdtemp) and removed with what it holds at exit, so that test runs at the same time (two
/// presets, two checkouts) never share a file name.
inline const std::filesystem::path& test_folder() {
  struct Folder {
    std::filesystem::path path;
    Folder() {
      std::string name = (std::filesystem::temp_directory_path() / "undulate-test-XXXXXX").string();
      if (mkdtemp(name.data()) == nullptr) {
        throw std::runtime_error("cannot make a temporary folder from " + name);
      }
      path = name;
    }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

}  // namespace undulate::tests
