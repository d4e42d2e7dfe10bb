// What main() does before and after any subcommand, so that the process's environment cannot
// turn into lost or misplaced output.
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "tools/cli/commands.h"

namespace wiresim::cli {

void PrepareProcess() {
  // A descriptor 0, 1 or 2 closed at start (`2>&-`, as cron and some daemons run programs)
  // would be taken by the first file opened, a CSV, and every message written to stderr would
  // land in it. Open /dev/null in its place: open() returns the lowest free descriptor.
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    int null_fd = ::open("/dev/null", O_RDWR);
    if (null_fd < 0) break;  // nothing better to do; the run itself may still work
    if (null_fd != fd) {     // cannot happen while the lower ones are open; be safe anyway
      ::dup2(null_fd, fd);
      ::close(null_fd);
    }
  }
  // One descriptor per Scope is open for the whole run; the usual soft limit (1024) is far
  // below the hard one. Raise it to the hard limit, as many servers do.
  struct rlimit limit;
  if (::getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &limit);
  }
}

int CheckStdout(int status) {
  std::cout.flush();
  errno = 0;
  int flushed = std::fflush(stdout);
  int err = errno;
  if (flushed == 0 && !std::ferror(stdout) && std::cout.good()) return status;
  std::cerr << "wiresim: error: cannot write to standard output: "
            << (err != 0 ? std::strerror(err) : "a write failed (a full disk?)")
            << "; the output is incomplete\n";
  return status != 0 ? status : 1;
}

}  // namespace wiresim::cli
