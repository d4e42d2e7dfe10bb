#include "engine/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>

#include "engine/diagnostics.h"

namespace wiresim {

namespace {

constexpr const char* kLockName = ".wiresim.lock";

std::mutex& LocksMutex() {
  static std::mutex m;
  return m;
}
// The locks this process holds, by folder (CreateFolder's key): flock() locks belong to one open
// file description, so a second open and flock of the same file by this process would fail.
std::map<std::string, std::weak_ptr<OutputFolderLock>>& Held() {
  static std::map<std::string, std::weak_ptr<OutputFolderLock>> held;
  return held;
}

std::string HolderPid(int fd) {
  char buf[32] = {};
  ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string pid = n > 0 ? std::string(buf, static_cast<size_t>(n)) : "";
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos ? "" : pid;
}

// Creates `dir` when missing; returns its identity (device and inode), the key under which this
// process shares its lock: two spellings of one folder (a relative and an absolute path, a
// symbolic link) are one key. One stat() where std::filesystem::canonical() took a readlink()
// per component of the absolute path.
std::string CreateFolder(const std::string& dir) {
  struct stat st;
  std::error_code ec;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    std::filesystem::create_directories(dir, ec);
    if (ec || ::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw DiagramError({}, "cannot create output directory '" + dir +
                                 "': " + (ec ? ec.message() : "a file of that name exists"));
  }
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
}

}  // namespace

OutputFolderLock::OutputFolderLock(std::string dir, std::string key, int fd)
    : dir_(std::move(dir)), key_(std::move(key)), fd_(fd) {}

std::shared_ptr<OutputFolderLock> OutputFolderLock::Acquire(const std::string& dir) {
  const std::string key = CreateFolder(dir);
  std::lock_guard<std::mutex> guard(LocksMutex());
  if (auto it = Held().find(key); it != Held().end())
    if (auto held = it->second.lock()) return held;
  std::string path = (std::filesystem::path(dir) / kLockName).string();
  int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0)
    throw DiagramError({}, "cannot lock output directory '" + dir + "': cannot open '" + path +
                               "': " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    int err = errno;
    std::string pid = HolderPid(fd);
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw DiagramError({}, "output directory '" + dir + "' is in use by another wiresim run" +
                                 (pid.empty() ? "" : " (pid " + pid + ")") +
                                 "; wait for it to end or choose another directory with -o");
    throw DiagramError({}, "cannot lock output directory '" + dir + "': " + std::strerror(err));
  }
  // The holder's pid, for the message of a second run. Failing to write it is harmless.
  std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; a second run says "in use" without naming it.
  }
  std::shared_ptr<OutputFolderLock> lock(new OutputFolderLock(dir, key, fd));
  Held()[key] = lock;
  return lock;
}

OutputFolderLock::~OutputFolderLock() {
  {
    std::lock_guard<std::mutex> guard(LocksMutex());
    if (auto it = Held().find(key_); it != Held().end() && it->second.expired()) Held().erase(it);
  }
  // Empty again, so that the folder's content after a run does not depend on a pid.
  if (::ftruncate(fd_, 0) != 0) {
    // Harmless: the next holder rewrites it.
  }
  ::close(fd_);  // releases the flock
}

StagedFiles::~StagedFiles() {
  if (!done_) Discard();
}

int StagedFiles::Open(const std::string& name) {
  std::filesystem::path dir(lock_->dir());
  File f{(dir / ("." + name + ".partial")).string(), (dir / name).string()};
  struct stat st;
  if (::stat(f.final_path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw DiagramError({}, "cannot write '" + f.final_path + "': " + std::strerror(EISDIR));
  int fd = ::open(f.temp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    int err = errno;
    throw DiagramError({}, "cannot write '" + f.final_path + "' (as '" + f.temp_path +
                               "' until the run ends): " + std::strerror(err) +
                               (err == EMFILE ? " (too many files open at once)" : ""));
  }
  files_.push_back(std::move(f));
  return fd;
}

std::string StagedFiles::Commit() {
  done_ = true;
  std::string first_error;
  for (const File& f : files_) {
    if (std::rename(f.temp_path.c_str(), f.final_path.c_str()) != 0 && first_error.empty())
      first_error =
          "cannot rename '" + f.temp_path + "' to '" + f.final_path + "': " + std::strerror(errno);
  }
  return first_error;
}

void StagedFiles::Discard() {
  done_ = true;
  for (const File& f : files_) ::unlink(f.temp_path.c_str());
}

}  // namespace wiresim
