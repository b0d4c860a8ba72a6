#include "undulate/io/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <map>
#include <mutex>

#include "undulate/core/error.hpp"

namespace undulate::io {
namespace {

// Paths of open temporaries, readable from a signal handler (fixed storage, atomic flags).
constexpr std::size_t kSlots = 16;
constexpr std::size_t kPathLength = 4096;
std::array<std::array<char, kPathLength>, kSlots> g_paths{};
std::array<std::atomic<bool>, kSlots> g_active{};
std::mutex g_slot_mutex;

int claim_slot(const std::string& path) {
  if (path.size() + 1 > kPathLength) return -1;
  std::lock_guard lock(g_slot_mutex);
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (!g_active[i].load()) {
      std::memcpy(g_paths[i].data(), path.c_str(), path.size() + 1);
      g_active[i].store(true);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void release_slot(int slot) {
  if (slot >= 0) g_active[static_cast<std::size_t>(slot)].store(false);
}

extern "C" void remove_temporaries_and_reraise(int signal_number) {
  for (std::size_t i = 0; i < kSlots; ++i) {
    if (g_active[i].load()) ::unlink(g_paths[i].data());
  }
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

// What this process committed through AtomicFiles and has not been asked for yet: by path, the
// file's identity and times as committed, and the digest of its bytes. Only a cache (the manifest
// reads a file whose entry is missing or stale), so it is simply emptied should it ever grow past
// kMaxWritten entries nobody asked for.
struct WrittenFile {
  dev_t device;
  ino_t inode;
  off_t size;
  timespec modified;
  timespec changed;
  std::string digest;
};
constexpr std::size_t kMaxWritten = 4096;
std::mutex g_written_mutex;
std::map<std::string, WrittenFile> g_written;

bool same_time(const timespec& a, const timespec& b) {
  return a.tv_sec == b.tv_sec && a.tv_nsec == b.tv_nsec;
}

std::string written_key(const std::filesystem::path& path) {
  return path.lexically_normal().string();
}

}  // namespace

AtomicFile::DigestingBuffer::DigestingBuffer() : area_(std::size_t{64} << 10) {
  setp(area_.data(), area_.data() + area_.size());
}

bool AtomicFile::DigestingBuffer::open(const std::filesystem::path& path) {
  file_.pubsetbuf(nullptr, 0);  // the put area here is the only buffer
  return file_.open(path, std::ios::binary | std::ios::out | std::ios::trunc) != nullptr;
}

bool AtomicFile::DigestingBuffer::write(const char* bytes, std::streamsize count) {
  if (count == 0) return !failed_;
  digest_.update(std::string_view(bytes, static_cast<std::size_t>(count)));
  if (file_.sputn(bytes, count) != count) failed_ = true;
  return !failed_;
}

int AtomicFile::DigestingBuffer::sync() {
  const bool written = write(pbase(), pptr() - pbase());
  setp(area_.data(), area_.data() + area_.size());
  return written ? 0 : -1;
}

AtomicFile::DigestingBuffer::int_type AtomicFile::DigestingBuffer::overflow(int_type c) {
  if (sync() != 0) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize AtomicFile::DigestingBuffer::xsputn(const char* bytes, std::streamsize count) {
  if (count <= epptr() - pptr()) {
    std::copy_n(bytes, count, pptr());
    pbump(static_cast<int>(count));
    return count;
  }
  // Past the area: what is pending, then the bytes themselves.
  if (sync() != 0 || !write(bytes, count)) return 0;
  return count;
}

void AtomicFile::DigestingBuffer::discard() {
  setp(area_.data(), area_.data() + area_.size());
  file_.close();
}

bool AtomicFile::DigestingBuffer::close() {
  const bool written = sync() == 0;
  return file_.close() != nullptr && written;
}

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const auto folder = target_.has_parent_path() ? target_.parent_path() : ".";
  temporary_ = folder / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  slot_ = claim_slot(temporary_.string());
  if (!buffer_.open(temporary_)) {
    release_slot(slot_);
    throw InputError(target_.string() +
                     ": cannot create the file (folder missing or not writable)");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    buffer_.discard();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
  release_slot(slot_);
}

void AtomicFile::commit() {
  if (!buffer_.close() || !out_)
    throw InputError(target_.string() + ": writing failed (disk full?)");
  std::error_code error;
  std::filesystem::rename(temporary_, target_, error);
  if (error) throw InputError(target_.string() + ": cannot rename into place: " + error.message());
  committed_ = true;
  struct stat status {};
  std::lock_guard lock(g_written_mutex);
  const std::string key = written_key(target_);
  if (::stat(target_.c_str(), &status) != 0) {
    g_written.erase(key);
    return;
  }
  if (g_written.size() >= kMaxWritten) g_written.clear();
  g_written[key] = {status.st_dev,  status.st_ino,  status.st_size,
                    status.st_mtim, status.st_ctim, buffer_.digest().hex()};
}

std::optional<std::string> written_file_digest(const std::filesystem::path& path) {
  std::lock_guard lock(g_written_mutex);
  const auto found = g_written.find(written_key(path));
  if (found == g_written.end()) return std::nullopt;
  const WrittenFile written = std::move(found->second);
  g_written.erase(found);
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0 || status.st_dev != written.device ||
      status.st_ino != written.inode || status.st_size != written.size ||
      !same_time(status.st_mtim, written.modified) || !same_time(status.st_ctim, written.changed)) {
    return std::nullopt;
  }
  return written.digest;
}

void write_file_atomically(const std::filesystem::path& target, const std::string& content) {
  AtomicFile file(target);
  file.stream() << content;
  file.commit();
}

void ensure_folder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder)) {
    throw InputError(folder.string() + ": cannot create the output folder" +
                     (error ? ": " + error.message() : ""));
  }
}

void install_cleanup_handlers() {
  std::signal(SIGINT, remove_temporaries_and_reraise);
  std::signal(SIGTERM, remove_temporaries_and_reraise);
}

}  // namespace undulate::io
