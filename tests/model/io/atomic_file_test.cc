#include "model/io/atomic_file.h"

#include <dirent.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace yawlab {
namespace {

using test::Contains;
using test::ErrorOf;
using test::RuntimeErrorOf;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::vector<std::string> ListDirectory(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* entry = ::readdir(d)) {
      const std::string name = entry->d_name;
      if (name != "." && name != "..") names.push_back(name);
    }
    ::closedir(d);
  }
  return names;
}

void RemoveTree(const std::string& path) {
  struct stat info;
  if (::lstat(path.c_str(), &info) != 0) return;
  if (S_ISDIR(info.st_mode)) {
    ::chmod(path.c_str(), 0700);
    for (const std::string& name : ListDirectory(path)) RemoveTree(path + "/" + name);
    ::rmdir(path.c_str());
  } else {
    ::unlink(path.c_str());
  }
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = ::testing::TempDir() + "atomic_file_test_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { RemoveTree(dir_); }

  std::string dir_;
};

// Both durabilities (with and without the fsyncs) write the same way.
constexpr Durability kDurabilities[] = {Durability::kSurvivesOsCrash,
                                        Durability::kSurvivesProcessCrash};

TEST_F(AtomicFileTest, WritesAndReplacesLeavingNoTemporaryFile) {
  for (const Durability durability : kDurabilities) {
    const std::string path = dir_ + "/metrics.json";
    WriteFileAtomic(path, "first", durability);
    EXPECT_EQ(ReadAll(path), "first");
    const std::string big(1 << 20, 'x');
    WriteFileAtomic(path, big, durability);
    EXPECT_EQ(ReadAll(path), big);
    WriteFileAtomic(path, "", durability);
    EXPECT_EQ(ReadAll(path), "");
    EXPECT_EQ(ListDirectory(dir_), std::vector<std::string>{"metrics.json"});
  }
}

// Written in pieces: the pieces in order once committed; before the commit, and when the writer
// goes away uncommitted (an exception on the way), the old file and no temporary file.
TEST_F(AtomicFileTest, AWriterInPiecesReplacesTheFileOnlyAtItsCommit) {
  const std::string path = dir_ + "/trace.csv";
  WriteFileAtomic(path, "old\n");
  {
    AtomicFileWriter abandoned(path, Durability::kSurvivesProcessCrash);
    abandoned.Write("new", 3);
    EXPECT_EQ(ReadAll(path), "old\n");
  }
  EXPECT_EQ(ReadAll(path), "old\n");
  EXPECT_EQ(ListDirectory(dir_), std::vector<std::string>{"trace.csv"});
  for (const Durability durability : kDurabilities) {
    WriteFileAtomic(path, "old\n");
    AtomicFileWriter file(path, durability);
    file.Write("a,b\n", 4);
    file.Write("1,2\n", 4);
    EXPECT_EQ(ReadAll(path), "old\n");
    file.Commit();
    EXPECT_EQ(ReadAll(path), "a,b\n1,2\n");
    EXPECT_EQ(ListDirectory(dir_), std::vector<std::string>{"trace.csv"});
  }
}

TEST_F(AtomicFileTest, MissingDirectoryNamesThePath) {
  const std::string path = dir_ + "/no/such/dir/trace.csv";
  const std::string message = RuntimeErrorOf([&] { WriteFileAtomic(path, "x"); });
  EXPECT_TRUE(Contains(message, "'" + path + "'"));
  EXPECT_TRUE(Contains(message, "No such file or directory"));
}

TEST_F(AtomicFileTest, TargetIsADirectoryKeepsItAndRemovesTheTemporary) {
  const std::string path = dir_ + "/out";
  EnsureDirectory(path);
  const std::string message = RuntimeErrorOf([&] { WriteFileAtomic(path, "x"); });
  EXPECT_TRUE(Contains(message, "'" + path + "'"));
  EXPECT_TRUE(Contains(message, "Is a directory"));
  EXPECT_EQ(ListDirectory(dir_), std::vector<std::string>{"out"});
}

// A folder that cannot be written (here: "inside" a regular file, which fails for root too, where
// permission bits would not).
TEST_F(AtomicFileTest, UnwritableDirectory) {
  const std::string file = dir_ + "/plain_file";
  WriteFileAtomic(file, "x");
  const std::string message = RuntimeErrorOf([&] { WriteFileAtomic(file + "/a.csv", "x"); });
  EXPECT_TRUE(Contains(message, file + "/a.csv"));
  EXPECT_TRUE(Contains(message, "Not a directory"));
}

// /proc takes no new files, not even from root: the temporary file cannot be created.
TEST_F(AtomicFileTest, DirectoryThatTakesNoFiles) {
  const std::string message =
      RuntimeErrorOf([] { WriteFileAtomic("/proc/yawlab_atomic_file_test.txt", "x"); });
  EXPECT_TRUE(Contains(message, "cannot write '/proc/yawlab_atomic_file_test.txt': "));
}

// A write that fails half way (here: the file-size limit, as a full disk would) leaves the old
// file untouched and no temporary file behind.
TEST_F(AtomicFileTest, FailedWriteKeepsTheOldFile) {
  for (const Durability durability : kDurabilities) {
    const std::string path = dir_ + "/trace.csv";
    WriteFileAtomic(path, "old content\n", durability);
    rlimit saved;
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    auto* const saved_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string message =
        RuntimeErrorOf([&] { WriteFileAtomic(path, std::string(100000, 'y'), durability); });
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, saved_handler);
    EXPECT_TRUE(Contains(message, "'" + path + "'"));
    EXPECT_TRUE(Contains(message, "File too large"));
    EXPECT_EQ(ReadAll(path), "old content\n");
    EXPECT_EQ(ListDirectory(dir_), std::vector<std::string>{"trace.csv"});
  }
}

TEST_F(AtomicFileTest, EnsureDirectoryCreatesParentsAndIsIdempotent) {
  const std::string nested = dir_ + "/a/b//c/";
  EnsureDirectory(nested);
  EnsureDirectory(nested);
  EnsureDirectory(dir_ + "/a/b/c");
  struct stat info;
  ASSERT_EQ(::stat((dir_ + "/a/b/c").c_str(), &info), 0);
  EXPECT_TRUE(S_ISDIR(info.st_mode));
  EXPECT_NO_THROW(EnsureDirectory(""));
  EXPECT_NO_THROW(EnsureDirectory("/"));
  WriteFileAtomic(nested + "file.txt", "z");
  EXPECT_EQ(ReadAll(dir_ + "/a/b/c/file.txt"), "z");
}

TEST_F(AtomicFileTest, EnsureDirectoryThroughAFileFails) {
  WriteFileAtomic(dir_ + "/plain", "x");
  const std::string message = RuntimeErrorOf([&] { EnsureDirectory(dir_ + "/plain/sub"); });
  EXPECT_TRUE(Contains(message, "cannot create directory '" + dir_ + "/plain/sub'"));
  EXPECT_TRUE(Contains(message, "'" + dir_ + "/plain' exists and is not a directory"));
}

// A destination that will not take the file is an error before anything is computed; a good one
// gets its folders made and is left exactly as it was (no probe file, no empty output).
TEST_F(AtomicFileTest, PrepareOutputFileMakesFoldersAndRejectsWhatCannotBeWritten) {
  PrepareOutputFile(dir_ + "/new/deeper/tuned.json");
  EXPECT_TRUE(ListDirectory(dir_ + "/new/deeper").empty());
  WriteFileAtomic(dir_ + "/new/deeper/tuned.json", "{}\n");
  PrepareOutputFile(dir_ + "/new/deeper/tuned.json");
  EXPECT_EQ(ReadAll(dir_ + "/new/deeper/tuned.json"), "{}\n");

  EXPECT_TRUE(Contains(RuntimeErrorOf([&] { PrepareOutputFile(dir_ + "/new"); }), "is a folder"));
  EXPECT_TRUE(Contains(RuntimeErrorOf([&] { PrepareOutputFile(""); }), "empty path"));
  WriteFileAtomic(dir_ + "/plain", "x");
  EXPECT_TRUE(Contains(RuntimeErrorOf([&] { PrepareOutputFile(dir_ + "/plain/out.json"); }),
                       "exists and is not a directory"));
  if (::geteuid() != 0) {  // root writes into read-only folders
    ASSERT_EQ(::mkdir((dir_ + "/locked").c_str(), 0500), 0);
    EXPECT_TRUE(Contains(RuntimeErrorOf([&] { PrepareOutputFile(dir_ + "/locked/out.json"); }),
                         "cannot write '" + dir_ + "/locked/out.json': Permission denied"));
  }
}

}  // namespace
}  // namespace yawlab
