// The folder a run writes into, kept from being mixed or destroyed.
//
// * A lock: DIR/.wiresim.lock, held with flock() for as long as any OutputFolderLock of this
//   process lives, holds the pid of its holder. A second run into the same folder (another
//   process) fails before anything is written, naming that pid. The kernel drops the lock when
//   the holder dies, however it dies, so a stale lock file never blocks a later run.
// * Staging: a file is written under a temporary name, DIR/.NAME.partial, and renamed to
//   DIR/NAME when the run ends, whether it succeeded, failed or was interrupted (the rows it
//   reached are then under the final name). A run that is killed outright (SIGKILL, a second
//   SIGINT, a crash, power loss) leaves the previous DIR/NAME untouched and its own rows in
//   DIR/.NAME.partial. Nothing already in the folder is truncated before the end of the run.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace wiresim {

// Shared by everything of this process that writes into one folder (the recorder, the CLI's
// run record): the lock is taken once and released when the last holder goes.
class OutputFolderLock {
 public:
  // Creates `dir` if needed and locks it. Throws DiagramError (exit 2) when the folder cannot be
  // created or another process holds the lock.
  static std::shared_ptr<OutputFolderLock> Acquire(const std::string& dir);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;
  const std::string& dir() const { return dir_; }

 private:
  OutputFolderLock(std::string dir, std::string key, int fd);
  std::string dir_;
  std::string key_;  // the folder's device and inode, for sharing within the process
  int fd_;
};

// Files staged in one folder under temporary names, renamed into place by Commit().
class StagedFiles {
 public:
  explicit StagedFiles(std::shared_ptr<OutputFolderLock> lock) : lock_(std::move(lock)) {}
  // Removes whatever was staged and not committed (a run that never started).
  ~StagedFiles();
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;

  // Opens DIR/.NAME.partial for writing (truncated) and returns its descriptor; the final path
  // is DIR/NAME. Throws DiagramError when it cannot be opened or when DIR/NAME is a directory.
  int Open(const std::string& name);
  const std::string& final_path(size_t i) const { return files_[i].final_path; }
  // Renames every staged file to its final name. Returns the first error ("" when none); the
  // files that could be renamed are.
  std::string Commit();
  // Removes every staged file (nothing is renamed).
  void Discard();

 private:
  struct File {
    std::string temp_path, final_path;
  };
  std::shared_ptr<OutputFolderLock> lock_;
  std::vector<File> files_;
  bool done_ = false;
};

}  // namespace wiresim
