#include "undulate/io/output_set.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <vector>

#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/bytes.hpp"

namespace undulate::io {
namespace fs = std::filesystem;
namespace {

// True unless the process certainly no longer exists.
bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH;
}

// The pid of the process that holds the flock on the open file `fd`, from the kernel's list of
// locks ("1: FLOCK  ADVISORY  WRITE PID MAJOR:MINOR:INODE 0 EOF", the device in hex), or "?".
// Matched by device and inode; else by the inode alone where one lock has it (btrfs lists the
// file system's device, stat a subvolume's). The pid is not written into the lock file: freeing
// a data block of a file unlinked while open costs its close 0.3 ms on ext4 (docs/performance.md
// ²⁰).
std::string lock_holder(int fd) {
  struct stat held {};
  std::ifstream locks("/proc/locks");
  if (::fstat(fd, &held) != 0 || !locks) return "?";
  char device[24];
  std::snprintf(device, sizeof device, "%02x:%02x:", major(held.st_dev), minor(held.st_dev));
  const std::string inode = std::to_string(held.st_ino);
  // 0: a holder the kernel cannot name in this process's pid namespace.
  const auto known = [](const std::string& pid) { return pid == "0" ? "?" : pid; };
  std::string by_inode;
  int inode_matches = 0;
  for (std::string line; std::getline(locks, line);) {
    std::istringstream fields(line);
    std::string id, kind, mode, access, pid, file;
    fields >> id >> kind >> mode >> access >> pid >> file;
    const auto colon = file.rfind(':');
    // A waiter's line reads "N: -> FLOCK ...".
    if (kind != "FLOCK" || colon == std::string::npos || file.substr(colon + 1) != inode) continue;
    if (file.compare(0, colon + 1, device) == 0) return known(pid);
    by_inode = pid;
    ++inode_matches;
  }
  return inode_matches == 1 ? known(by_inode) : "?";
}

// The pid at the end of "PREFIX<pid>", or -1 when the name does not have that form.
long pid_suffix(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = name.substr(prefix.size());
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return -1;
  return std::stol(digits);
}

// The manifest's entries: each name, and for a file the digest of what was committed.
std::map<std::string, std::string> read_manifest_entries(
    const fs::path& folder, const char* listing = OutputSet::kManifest) {
  std::map<std::string, std::string> entries;
  std::ifstream in(folder / listing);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto tab = line.find('\t');
    entries[line.substr(0, tab)] = tab == std::string::npos ? "" : line.substr(tab + 1);
  }
  return entries;
}

// The previous run's files: those its manifest or failure record lists.
std::set<std::string> read_previous_set(const fs::path& folder) {
  std::set<std::string> names;
  for (const char* listing : {OutputSet::kManifest, OutputSet::kFailureRecord}) {
    for (const auto& [name, digest] : read_manifest_entries(folder, listing)) names.insert(name);
  }
  return names;
}

bool is_listing(const std::string& name) {
  return name == OutputSet::kManifest || name == OutputSet::kFailureRecord;
}

// Read in chunks: a field of 2001² points is a CSV of a gigabyte or more. A chunk that stays in
// the cache, and whose pages are not new to the process each time.
std::string file_digest(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  thread_local std::vector<char> chunk(std::size_t{64} << 10);
  Digest digest;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    digest.update(std::string_view(chunk.data(), static_cast<std::size_t>(in.gcount())));
  }
  return digest.hex();
}

std::vector<std::string> list(const fs::path& folder) {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool exchange(const fs::path& a, const fs::path& b) {
#ifdef RENAME_EXCHANGE
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0;
#else
  (void)a;
  (void)b;
  errno = ENOSYS;
  return false;
#endif
}

[[noreturn]] void fail(const fs::path& target, const std::string& what, int error_number) {
  throw InputError(target.string() + ": " + what + ": " + std::strerror(error_number));
}

}  // namespace

OutputSet::OutputSet(fs::path target) : target_(std::move(target)) {
  if (target_.empty()) throw InputError("output folder: empty path");
  target_ = target_.lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();  // "out/" → "out"
  if (target_.filename() == "." || target_.filename() == "..") target_ = fs::absolute(target_);
  target_ = target_.lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();
  if (target_.filename().empty()) {  // "/", or ".." from the root's child
    throw InputError(target_.string() + ": the filesystem root cannot be an output folder");
  }
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  ensure_folder(parent);
  std::error_code error;
  if (fs::exists(target_, error) && !fs::is_directory(target_, error)) {
    throw InputError(target_.string() + ": exists and is not a folder");
  }
  const std::string name = target_.filename().string();
  lock_path_ = parent / ("." + name + ".lock");
  staging_ = parent / ("." + name + ".staging-" + std::to_string(::getpid()));
  lock();
  remove_stale();
  fs::remove_all(staging_, error);
  fs::create_directory(staging_, error);
  if (error) {
    ::close(lock_fd_);
    throw InputError(target_.string() + ": cannot create the staging folder " + staging_.string() +
                     ": " + error.message());
  }
}

OutputSet::~OutputSet() {
  std::error_code ignored;
  if (!committed_) fs::remove_all(staging_, ignored);
  if (lock_fd_ >= 0) {
    ::unlink(lock_path_.c_str());  // still holding the lock: a waiting run re-checks the inode
    ::close(lock_fd_);
  }
}

void OutputSet::lock() {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) fail(target_, "cannot create the lock file " + lock_path_.string(), errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error_number = errno;
      const std::string pid = error_number == EWOULDBLOCK ? lock_holder(fd) : "";
      ::close(fd);
      if (error_number != EWOULDBLOCK) {
        fail(target_, "cannot lock " + lock_path_.string(), error_number);
      }
      throw InputError(target_.string() + ": another undulate run (pid " + pid +
                       ") is writing to this folder; wait for it or choose another output folder");
    }
    // The holder before us may have unlinked the file after we opened it: lock the live one.
    struct stat open_stat {
    }, path_stat{};
    if (::fstat(fd, &open_stat) == 0 && ::stat(lock_path_.c_str(), &path_stat) == 0 &&
        open_stat.st_ino == path_stat.st_ino && open_stat.st_dev == path_stat.st_dev) {
      lock_fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw InputError(target_.string() + ": cannot take the lock " + lock_path_.string());
}

void OutputSet::remove_stale() const {
  // We hold the lock, so no live run is writing this target: other staging folders are stale.
  const fs::path parent = staging_.parent_path();
  const std::string prefix = "." + target_.filename().string() + ".staging-";
  std::error_code error;
  for (const auto& name : list(parent)) {
    const long pid = pid_suffix(name, prefix);
    if (pid >= 0 && pid != ::getpid()) fs::remove_all(parent / name, error);
  }
  // Temporaries of AtomicFiles whose process was killed (SIGKILL leaves no chance to clean).
  for (const auto& name : list(target_)) {
    const auto at = name.rfind(".tmp-");
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    const long pid = pid_suffix(name.substr(at), ".tmp-");
    if (pid >= 0 && !process_alive(pid)) fs::remove(target_ / name, error);
  }
}

bool output_set_intact(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_regular_file(folder / OutputSet::kManifest, error)) return false;
  for (const auto& [name, digest] : read_manifest_entries(folder)) {
    const fs::path entry = folder / name;
    if (!fs::exists(entry, error)) return false;
    if (!digest.empty() && (!fs::is_regular_file(entry, error) || file_digest(entry) != digest)) {
      return false;
    }
  }
  return true;
}

std::vector<std::string> OutputSet::entries() const {
  std::vector<std::string> names = list(staging_);
  names.erase(std::remove_if(names.begin(), names.end(), is_listing), names.end());
  return names;
}

void OutputSet::keep_only(const std::vector<std::string>& names) {
  std::error_code error;
  for (const auto& name : entries()) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      fs::remove_all(staging_ / name, error);
    }
  }
}

void OutputSet::commit() {
  put_in_place(kManifest);
}

void OutputSet::commit_failure() {
  put_in_place(kFailureRecord);
}

void OutputSet::put_in_place(const char* listing) {
  UNDULATE_ASSERT(!committed_, "OutputSet committed twice");
  const char* other = std::string_view(listing) == kManifest ? kFailureRecord : kManifest;
  const std::vector<std::string> fresh = entries();
  {
    std::string manifest;
    std::error_code ignored;
    for (const auto& name : fresh) {
      manifest += name;
      const fs::path path = staging_ / name;
      if (fs::is_regular_file(path, ignored)) {
        // A file written through an AtomicFile was digested as it was written.
        const std::optional<std::string> written = written_file_digest(path);
        manifest += '\t' + (written ? *written : file_digest(path));
      }
      manifest += '\n';
    }
    write_file_atomically(staging_ / listing, manifest);
  }
  std::error_code error;
  if (!fs::exists(target_, error)) {
    if (::rename(staging_.c_str(), target_.c_str()) != 0) {
      fail(target_, "cannot move the results into place", errno);
    }
    committed_ = true;
    return;
  }
  const std::set<std::string> previous = read_previous_set(target_);
  bool foreign = false;
  for (const auto& name : list(target_)) {
    if (!is_listing(name) && previous.count(name) == 0) foreign = true;
  }
  // Never swap away the working directory (an empty `--out .`): merge into it instead.
  if (fs::equivalent(target_, fs::current_path(), error)) foreign = true;
  if (!foreign && exchange(staging_, target_)) {
    committed_ = true;
    fs::remove_all(staging_, error);  // now the previous set
    return;
  }
  // The target holds other files too (or cannot be exchanged): replace ours one by one, the
  // previous run's other listing removed first (a failure never leaves a manifest claiming a
  // complete set, even while its files are moved in).
  fs::remove(target_ / other, error);
  for (const auto& name : fresh) {
    const fs::path destination = target_ / name;
    if (fs::is_directory(destination, error) || fs::is_directory(staging_ / name, error)) {
      const fs::path aside = staging_ / (".replaced-" + name);
      if (fs::exists(destination, error) && ::rename(destination.c_str(), aside.c_str()) != 0) {
        fail(target_, "cannot replace " + destination.string(), errno);
      }
    }
    if (::rename((staging_ / name).c_str(), destination.c_str()) != 0) {
      fail(target_, "cannot move " + name + " into place", errno);
    }
  }
  for (const auto& name : previous) {
    if (std::find(fresh.begin(), fresh.end(), name) == fresh.end() &&
        name.find('/') == std::string::npos && name != "." && name != "..") {
      fs::remove_all(target_ / name, error);
    }
  }
  if (::rename((staging_ / listing).c_str(), (target_ / listing).c_str()) != 0) {
    fail(target_, "cannot record the output set", errno);
  }
  committed_ = true;
  fs::remove_all(staging_, error);
}

}  // namespace undulate::io
