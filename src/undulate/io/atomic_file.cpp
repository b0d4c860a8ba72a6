#include "undulate/io/atomic_file.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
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

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const auto folder = target_.has_parent_path() ? target_.parent_path() : ".";
  temporary_ = folder / ("." + target_.filename().string() + ".tmp-" + std::to_string(::getpid()));
  slot_ = claim_slot(temporary_.string());
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    release_slot(slot_);
    throw InputError(target_.string() +
                     ": cannot create the file (folder missing or not writable)");
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
  release_slot(slot_);
}

void AtomicFile::commit() {
  out_.flush();
  out_.close();
  if (!out_) throw InputError(target_.string() + ": writing failed (disk full?)");
  std::error_code error;
  std::filesystem::rename(temporary_, target_, error);
  if (error) throw InputError(target_.string() + ": cannot rename into place: " + error.message());
  committed_ = true;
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
