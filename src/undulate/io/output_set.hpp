#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace undulate::io {

/// A run's output folder, whose files appear together or not at all (issue #13).
///
/// The run writes every file under folder(), a hidden staging folder `.NAME.staging-PID` beside
/// the target; commit() puts the whole set in place. Destroyed without commit() (an error, an
/// exception), it removes the staging folder and the target keeps its previous set untouched.
///
/// - Lock: `.NAME.lock` beside the target is held (flock) from construction to destruction; a
///   second run into the same folder is refused with an InputError naming the folder and the
///   other run's pid. The kernel drops the lock when a process dies, so a killed run never
///   blocks the next one.
/// - Stale files: with the lock held, staging folders of other (dead) processes for the same
///   target, and `.FILE.tmp-PID` temporaries of dead processes in the target, are removed.
/// - commit(): the set's names, and each file's digest (io::digest of its bytes), are recorded in
///   `.undulate-output` inside the folder (output_set_intact checks them); commit_failure()
///   records them in `.undulate-failed` instead. A target
///   that does not exist is created by one rename; one that holds only the previous run's set (as
///   listed in its `.undulate-output` or `.undulate-failed`) is swapped with the staging folder in
///   one atomic exchange (renameat2 RENAME_EXCHANGE), so readers see the old set or the new one,
///   never a mix. A target that also holds other files (the user's, another command's) keeps them:
///   the new files are renamed in one by one (each atomically), and files of the previous set that
///   the new one lacks are removed, so no stale result survives beside new ones.
class OutputSet {
 public:
  explicit OutputSet(std::filesystem::path target);
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();

  /// Where the run writes its files (exists from construction).
  const std::filesystem::path& folder() const { return staging_; }
  /// The final folder.
  const std::filesystem::path& target() const { return target_; }
  /// Names of the entries written so far (top level of folder(), sorted).
  std::vector<std::string> entries() const;
  /// Removes from the staging folder every entry not named (e.g. partial figures).
  void keep_only(const std::vector<std::string>& names);
  /// Puts the set in place; InputError naming the folder when that fails.
  void commit();
  /// Puts the files written so far in place as the record of a run that failed (e.g.
  /// optimize.json with its status and history): like commit(), it replaces the previous set (or
  /// failure record) whole, but lists the files in kFailureRecord, never kManifest, so that the
  /// folder does not claim a complete result set (output_set_intact is false: `undulate paper`
  /// runs such a command again) and the next run replaces those files as a set.
  void commit_failure();

  /// The manifest file's name inside a committed folder.
  static constexpr const char* kManifest = ".undulate-output";
  /// The list of a failed run's files (commit_failure), instead of the manifest.
  static constexpr const char* kFailureRecord = ".undulate-failed";

 private:
  void lock();
  void remove_stale() const;
  void put_in_place(const char* listing);

  std::filesystem::path target_;
  std::filesystem::path staging_;
  std::filesystem::path lock_path_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

/// Whether `folder` holds a committed output set as it was committed: its `.undulate-output`
/// exists and every entry it lists is there, each file with the bytes it had (a journal's
/// finished commands are resumed only if so).
bool output_set_intact(const std::filesystem::path& folder);

}  // namespace undulate::io
