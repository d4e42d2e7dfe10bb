// Starts the wiresim binary in a child process without waiting for it, for the tests that
// signal or watch a running process (hardening_test.cc, reliability_test.cc).
#pragma once

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include <string>
#include <vector>

namespace wiresim::testing {

// Starts `wiresim args...`, its stderr into `err_path`, stdin and stdout on /dev/null; returns
// its pid. The child exits 127 if the binary cannot be executed.
inline pid_t SpawnWiresim(const std::vector<std::string>& args, const std::string& err_path) {
  pid_t pid = fork();
  if (pid == 0) {
    int fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    std::vector<char*> argv{const_cast<char*>(WIRESIM_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(WIRESIM_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

}  // namespace wiresim::testing
