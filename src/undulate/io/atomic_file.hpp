#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "undulate/io/bytes.hpp"

namespace undulate::io {

/// A result file written atomically: the content goes to a hidden temporary file in the target's
/// folder, renamed into place by commit(). Destroyed without commit(), or interrupted by SIGINT or
/// SIGTERM (see install_cleanup_handlers), it deletes the temporary, so no partial result remains.
/// The bytes are digested (io/bytes.hpp) on their way to the file: written_file_digest gives an
/// output set's manifest the digest of a committed file without reading it back.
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
  // A put area in front of the file whose contents are digested as they are written out.
  class DigestingBuffer : public std::streambuf {
   public:
    DigestingBuffer();
    bool open(const std::filesystem::path& path);
    /// Writes out what is pending and closes the file; false when any write failed.
    bool close();
    /// Closes the file without writing what is pending.
    void discard();
    const Digest& digest() const { return digest_; }

   protected:
    int_type overflow(int_type c) override;
    std::streamsize xsputn(const char* bytes, std::streamsize count) override;
    int sync() override;

   private:
    bool write(const char* bytes, std::streamsize count);
    std::filebuf file_;
    Digest digest_;
    std::vector<char> area_;
    bool failed_ = false;
  };

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  DigestingBuffer buffer_;
  std::ostream out_{&buffer_};
  int slot_ = -1;
  bool committed_ = false;
};

/// The digest of `path`'s bytes if this process committed an AtomicFile to that path and it is
/// still the file committed (the same inode, size, modification and change times); nothing
/// otherwise. Given once: the entry is forgotten when asked for, as by OutputSet's manifest. A
/// rewrite in place to the same size within one tick of the file system's clock goes unseen;
/// undulate writes its results only through AtomicFiles.
std::optional<std::string> written_file_digest(const std::filesystem::path& path);

/// Writes `content` to `target` through an AtomicFile.
void write_file_atomically(const std::filesystem::path& target, const std::string& content);

/// Creates `folder` (and parents); InputError naming it when that fails.
void ensure_folder(const std::filesystem::path& folder);

/// Installs SIGINT/SIGTERM handlers that delete open temporaries, then re-raise the signal.
void install_cleanup_handlers();

}  // namespace undulate::io
