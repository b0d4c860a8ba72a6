#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace undulate::io {

/// A result file written atomically: the content goes to a hidden temporary file in the target's
/// folder, renamed into place by commit(). Destroyed without commit(), or interrupted by SIGINT or
/// SIGTERM (see install_cleanup_handlers), it deletes the temporary, so no partial result remains.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return out_; }
  /// Flushes, checks for write errors (InputError naming the file) and renames into place.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream out_;
  int slot_ = -1;
  bool committed_ = false;
};

/// Writes `content` to `target` through an AtomicFile.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

/// Creates `folder` (and parents); InputError naming it when that fails.
void ensure_folder(const std::filesystem::path& folder);

/// Installs SIGINT/SIGTERM handlers that delete open temporaries, then re-raise the signal.
void install_cleanup_handlers();

}  // namespace undulate::io
