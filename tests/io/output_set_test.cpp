// Run-level atomic output (issue #13): a run's files appear as a set or not at all, stale
// staging folders of dead runs are removed, and a second writer to the same folder is refused.
#include "undulate/io/output_set.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_folder.hpp"
#include "undulate/core/error.hpp"
#include "undulate/io/atomic_file.hpp"
#include "undulate/io/bytes.hpp"

namespace undulate::io {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path fresh_root(const std::string& name) {
  const fs::path root = undulate::tests::test_folder() / ("outset-" + name);
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A pid that certainly belonged to a process that has exited.
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

std::vector<std::string> hidden_entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) {
    const auto name = e.path().filename().string();
    if (name[0] == '.') names.push_back(name);
  }
  return names;
}

TEST(OutputSet, NewFolderAppearsOnlyOnCommit) {
  const fs::path root = fresh_root("new");
  const fs::path out = root / "out";
  {
    OutputSet set(out);
    write_file_atomically(set.folder() / "a.csv", "1\n");
    write_file_atomically(set.folder() / "b.json", "{}\n");
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(set.entries(), (std::vector<std::string>{"a.csv", "b.json"}));
    set.commit();
  }
  EXPECT_EQ(read(out / "a.csv"), "1\n");
  EXPECT_EQ(read(out / OutputSet::kManifest),
            "a.csv\t" + digest("1\n") + "\nb.json\t" + digest("{}\n") + "\n");
  EXPECT_TRUE(hidden_entries(root).empty());  // no staging folder, no lock file left
}

TEST(OutputSet, FailedRunLeavesThePreviousSetWhole) {
  const fs::path out = fresh_root("failed") / "out";
  {
    OutputSet set(out);
    write_file_atomically(set.folder() / "a.csv", "old a\n");
    write_file_atomically(set.folder() / "b.csv", "old b\n");
    set.commit();
  }
  try {
    OutputSet set(out);
    write_file_atomically(set.folder() / "a.csv", "new a\n");
    throw ComputationError("the run fails after writing a.csv");
  } catch (const ComputationError&) {
  }
  EXPECT_EQ(read(out / "a.csv"), "old a\n");
  EXPECT_EQ(read(out / "b.csv"), "old b\n");
  EXPECT_TRUE(hidden_entries(out.parent_path()).empty());
}

TEST(OutputSet, NewSetReplacesTheOldOneWithoutLeftovers) {
  const fs::path out = fresh_root("replace") / "out";
  {
    OutputSet set(out);
    write_file_atomically(set.folder() / "shape.csv", "old\n");
    write_file_atomically(set.folder() / "strides.csv", "old\n");
    fs::create_directories(set.folder() / "sub");
    write_file_atomically(set.folder() / "sub" / "x.json", "old\n");
    set.commit();
  }
  {
    OutputSet set(out);
    write_file_atomically(set.folder() / "shape.csv", "new\n");
    fs::create_directories(set.folder() / "sub");
    write_file_atomically(set.folder() / "sub" / "y.json", "new\n");
    set.commit();
  }
  EXPECT_EQ(read(out / "shape.csv"), "new\n");
  EXPECT_FALSE(fs::exists(out / "strides.csv"));  // the old set's, not produced this time
  EXPECT_FALSE(fs::exists(out / "sub" / "x.json"));
  EXPECT_TRUE(fs::exists(out / "sub" / "y.json"));
}

TEST(OutputSet, OtherFilesInTheFolderAreKept) {
  const fs::path out = fresh_root("foreign") / "out";
  fs::create_directories(out);
  write_file_atomically(out / "notes.txt", "mine\n");
  write_file_atomically(out / "shape.csv", "from an older version\n");
  for (const char* content : {"first\n", "second\n"}) {
    OutputSet set(out);
    write_file_atomically(set.folder() / "shape.csv", content);
    if (std::string(content) == "first\n") write_file_atomically(set.folder() / "old.csv", "x");
    set.commit();
  }
  EXPECT_EQ(read(out / "notes.txt"), "mine\n");
  EXPECT_EQ(read(out / "shape.csv"), "second\n");
  EXPECT_FALSE(fs::exists(out / "old.csv"));
}

TEST(OutputSet, SecondWriterIsRefusedNamingThePid) {
  const fs::path out = fresh_root("lock") / "out";
  {
    OutputSet first(out);
    // flock is per open file description: a second OutputSet in this process conflicts too.
    try {
      OutputSet second(out);
      FAIL() << "a second writer was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("another undulate run (pid " + std::to_string(::getpid()) +
                                      ") is writing to this folder"));
    }
    first.commit();
  }
  OutputSet third(out);  // free again once the first is done
  third.commit();
}

TEST(OutputSet, StaleStagingAndTemporariesOfDeadRunsAreRemoved) {
  const fs::path root = fresh_root("stale");
  const fs::path out = root / "out";
  const std::string pid = std::to_string(dead_pid());
  fs::create_directories(root / (".out.staging-" + pid));
  write_file_atomically(root / (".out.staging-" + pid) / "half.csv", "partial");
  fs::create_directories(out);
  write_file_atomically(out / (".shape.csv.tmp-" + pid), "partial");
  write_file_atomically(out / ".keep.tmp-notapid", "not ours");
  {
    OutputSet set(out);
    EXPECT_FALSE(fs::exists(root / (".out.staging-" + pid)));
    EXPECT_FALSE(fs::exists(out / (".shape.csv.tmp-" + pid)));
    EXPECT_TRUE(fs::exists(out / ".keep.tmp-notapid"));
    write_file_atomically(set.folder() / "shape.csv", "new\n");
    set.commit();
  }
  EXPECT_EQ(read(out / "shape.csv"), "new\n");
}

TEST(OutputSet, KilledRunIsCleanedByTheNext) {
  const fs::path root = fresh_root("killed");
  const fs::path out = root / "out";
  const pid_t child = ::fork();
  if (child == 0) {
    OutputSet set(out);
    write_file_atomically(set.folder() / "a.csv", "partial");
    ::_exit(3);  // dies without destructors: its staging folder and lock file stay
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_EQ(WEXITSTATUS(status), 3);
  EXPECT_TRUE(fs::exists(root / (".out.staging-" + std::to_string(child))));
  {
    OutputSet set(out);  // the dead run's lock is free; its staging folder is removed
    EXPECT_FALSE(fs::exists(root / (".out.staging-" + std::to_string(child))));
    set.commit();
  }
  EXPECT_FALSE(fs::exists(out / "a.csv"));
}

TEST(OutputSet, TargetThatIsAFileIsAnInputError) {
  const fs::path root = fresh_root("file");
  write_file_atomically(root / "out", "a file");
  EXPECT_THROW(OutputSet(root / "out"), InputError);
  EXPECT_THROW(OutputSet(root / "out" / "below"), InputError);
}

// `--out /` had merged a run's files into the filesystem root.
TEST(OutputSet, TheFilesystemRootIsRefused) {
  for (const char* root : {"/", "//", "/.", "/.."}) {
    try {
      OutputSet set{fs::path(root)};
      FAIL() << root << " was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("the filesystem root cannot be an output folder"),
                std::string::npos)
          << error.what();
    }
  }
}

// What a journal resumes from: the set as committed, every listed entry there with its bytes.
// The manifest's digests: of the bytes as an AtomicFile wrote them (in pieces below and beyond
// its 64 KiB buffer), and read back for a file written some other way or changed since.
TEST(OutputSet, ManifestDigestsAreOfTheCommittedBytes) {
  const fs::path root = fresh_root("digests");
  const fs::path out = root / "out";
  const std::string big(std::size_t{200} << 10, 'x');
  const auto write_pieces = [&big](const fs::path& path) {
    AtomicFile file(path);
    for (int k = 0; k < 5000; ++k) file.stream() << k << ',';
    file.stream() << big << '\n';
    file.commit();
  };
  std::string expected;
  {
    OutputSet set(out);
    // Given once, as the digest of the bytes read back.
    write_pieces(set.folder() / "probe.csv");
    const std::string pieces = read(set.folder() / "probe.csv");
    EXPECT_EQ(written_file_digest(set.folder() / "probe.csv"), digest(pieces));
    EXPECT_EQ(written_file_digest(set.folder() / "probe.csv"), std::nullopt);
    fs::remove(set.folder() / "probe.csv");
    write_pieces(set.folder() / "a.csv");
    std::ofstream(set.folder() / "b.txt") << "plain";
    EXPECT_EQ(written_file_digest(set.folder() / "b.txt"), std::nullopt);
    write_file_atomically(set.folder() / "c.json", "{}\n");
    std::ofstream(set.folder() / "c.json", std::ios::app) << "edited";
    // Replaced by another file under its name.
    write_file_atomically(root / "d.json", "{\"d\": 1}\n");
    write_file_atomically(set.folder() / "d.json", "{\"d\": 2}\n");
    fs::rename(root / "d.json", set.folder() / "d.json");
    expected = "a.csv\t" + digest(pieces) + "\nb.txt\t" + digest("plain") + "\nc.json\t" +
               digest("{}\nedited") + "\nd.json\t" + digest("{\"d\": 1}\n") + "\n";
    set.commit();
  }
  EXPECT_EQ(read(out / OutputSet::kManifest), expected);
  EXPECT_TRUE(output_set_intact(out));
}

TEST(OutputSet, IntactOnlyAsCommitted) {
  const fs::path root = fresh_root("intact");
  const fs::path out = root / "out";
  EXPECT_FALSE(output_set_intact(out));
  {
    OutputSet set(out);
    write_file_atomically(set.folder() / "a.csv", "1,2\n");
    fs::create_directory(set.folder() / "figures");
    write_file_atomically(set.folder() / "figures" / "f.png", "png");
    set.commit();
  }
  EXPECT_TRUE(output_set_intact(out));
  write_file_atomically(out / "a.csv", "1,nan\n");  // edited
  EXPECT_FALSE(output_set_intact(out));
  write_file_atomically(out / "a.csv", "1,2\n");
  EXPECT_TRUE(output_set_intact(out));
  fs::remove_all(out / "figures");
  EXPECT_FALSE(output_set_intact(out));
  fs::create_directory(out / "figures");
  fs::remove(out / OutputSet::kManifest);
  EXPECT_FALSE(output_set_intact(out));
}

TEST(OutputSet, KeepOnlyDropsPartialExtras) {
  const fs::path out = fresh_root("keep") / "out";
  OutputSet set(out);
  write_file_atomically(set.folder() / "data.csv", "1");
  write_file_atomically(set.folder() / "half.png", "x");
  set.keep_only({"data.csv"});
  EXPECT_EQ(set.entries(), std::vector<std::string>{"data.csv"});
  set.commit();
  EXPECT_FALSE(fs::exists(out / "half.png"));
}

// A failed run's record (optimize.json marked failed): it replaces the previous set whole, as a
// commit does, but under `.undulate-failed`, never the manifest, so the folder never claims a
// complete result set; the next run replaces the record as a set (probe finding: a failed
// optimize had left its JSON beside the previous run's loop).
TEST(OutputSet, FailureRecordReplacesTheSetAndClaimsNoResult) {
  const fs::path out = fresh_root("failure") / "out";
  auto write_set = [&](const std::map<std::string, std::string>& files, bool failed) {
    OutputSet set(out);
    for (const auto& [name, text] : files) write_file_atomically(set.folder() / name, text);
    failed ? set.commit_failure() : set.commit();
  };
  auto listing = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  };
  // Into a new folder.
  write_set({{"run.json", "failed 1"}}, true);
  EXPECT_EQ(listing(), (std::vector<std::string>{".undulate-failed", "run.json"}));
  EXPECT_EQ(read(out / OutputSet::kFailureRecord), "run.json\t" + digest("failed 1") + "\n");
  EXPECT_FALSE(output_set_intact(out));
  // A complete set over the record: the record's files go, the manifest comes.
  write_set({{"loop.csv", "loop"}, {"result.json", "ok"}}, false);
  EXPECT_EQ(listing(), (std::vector<std::string>{".undulate-output", "loop.csv", "result.json"}));
  EXPECT_TRUE(output_set_intact(out));
  // A record over the complete set: none of its files, and no manifest, survive.
  write_set({{"result.json", "failed 2"}}, true);
  EXPECT_EQ(listing(), (std::vector<std::string>{".undulate-failed", "result.json"}));
  EXPECT_EQ(read(out / "result.json"), "failed 2");
  EXPECT_FALSE(output_set_intact(out));
  // Beside someone else's file (committed file by file): the same, and their file is kept.
  write_set({{"loop.csv", "loop"}, {"result.json", "ok"}}, false);
  write_file_atomically(out / "notes.txt", "mine");
  write_set({{"result.json", "failed 3"}}, true);
  EXPECT_EQ(listing(), (std::vector<std::string>{".undulate-failed", "notes.txt", "result.json"}));
  EXPECT_FALSE(output_set_intact(out));
  write_set({{"loop.csv", "loop 2"}, {"result.json", "ok 2"}}, false);
  EXPECT_EQ(listing(),
            (std::vector<std::string>{".undulate-output", "loop.csv", "notes.txt", "result.json"}));
  EXPECT_TRUE(output_set_intact(out));
}

}  // namespace
}  // namespace undulate::io
