#include "engine/event_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "engine/diagnostics.h"

namespace wiresim {

std::string QuoteCsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

EventLog::EventLog(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw DiagramError({}, "cannot write '" + path + "': " + std::strerror(errno));
  buffer_ = "time,block,event,detail\n";
  try {
    Flush();
  } catch (const std::runtime_error& e) {
    ::close(fd_);
    fd_ = -1;
    throw DiagramError({}, e.what());
  }
}

EventLog::~EventLog() {
  if (fd_ < 0) return;
  try {
    Flush();
  } catch (...) {
    // Destruction after an error: the error was reported already.
  }
  ::close(fd_);
}

void EventLog::Add(double time, const std::string& block, const std::string& event,
                   const std::string& detail) {
  if (fd_ < 0) {
    records_.push_back({time, block, event, detail});
    return;
  }
  char buf[40];
  auto res = std::to_chars(buf, buf + sizeof buf, time);  // shortest round-trip form
  buffer_.append(buf, res.ptr);
  buffer_ += ',' + QuoteCsvField(block) + ',' + event + ',' + QuoteCsvField(detail) + '\n';
  if (buffer_.size() > (1 << 16)) Flush();
}

void EventLog::Flush() {
  if (fd_ < 0) return;
  size_t done = 0;
  while (done < buffer_.size()) {
    ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      buffer_.clear();
      throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  buffer_.clear();
}

}  // namespace wiresim
