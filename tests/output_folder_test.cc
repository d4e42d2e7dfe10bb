// engine/output_folder.h: within one process, every spelling of a folder (relative, absolute,
// through a symbolic link) shares one lock, identified by the folder's device and inode; other
// folders get their own; a missing folder is created, a file in its place is an error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "engine/diagnostics.h"
#include "engine/output_folder.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

namespace fs = std::filesystem;

TEST(OutputFolderLock, EverySpellingOfAFolderSharesOneLock) {
  const fs::path dir = testing::TempDir();
  const fs::path folder = dir / "runs" / "a";
  auto lock = OutputFolderLock::Acquire(folder.string());  // created, parents included
  ASSERT_TRUE(fs::is_directory(folder));
  fs::create_directory_symlink(folder, dir / "link");
  EXPECT_EQ(OutputFolderLock::Acquire((dir / "link").string()), lock);
  EXPECT_EQ(OutputFolderLock::Acquire((dir / "runs" / "." / "a" / "").string()), lock);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir / "runs");
  auto relative = OutputFolderLock::Acquire("a");
  fs::current_path(cwd);
  EXPECT_EQ(relative, lock);
  auto other = OutputFolderLock::Acquire((dir / "runs" / "b").string());
  EXPECT_NE(other, lock);
  EXPECT_EQ(other->dir(), (dir / "runs" / "b").string());
}

TEST(OutputFolderLock, AFileWhereTheFolderShouldBeIsAnError) {
  const std::string dir = testing::TempDir();
  testing::Write(dir, "taken", "x");
  EXPECT_THROW(OutputFolderLock::Acquire(dir + "/taken"), DiagramError);
  EXPECT_THROW(OutputFolderLock::Acquire(dir + "/taken/sub"), DiagramError);
}

}  // namespace
}  // namespace wiresim
