// Located errors, written the way compilers write them: FILE:LINE:COL: error: MESSAGE.
#pragma once

#include <stdexcept>
#include <string>

namespace wiresim {

// A place in a source file; line and column are 1-based. An empty file means "no location".
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;

  bool known() const { return !file.empty(); }
  std::string ToString() const;  // "file:line:col" (or "file" when line is 0)
};

// Text from a file as quoted in a message: control characters written as escapes (\n, \t,
// \x00), and anything longer than `max` characters cut to its start, an ellipsis and its
// length, so that a message never carries a whole file or a 10 MB value.
std::string Excerpt(const std::string& text, size_t max = 80);

// An invalid diagram or command line: nothing was simulated (exit status 2).
class DiagramError : public std::runtime_error {
 public:
  DiagramError(SourceLoc loc, std::string message);
  const SourceLoc& loc() const { return loc_; }
  const std::string& message() const { return message_; }
  // "file:line:col: error: message", or "error: message" without a location.
  std::string Formatted() const;

 private:
  SourceLoc loc_;
  std::string message_;
};

// A problem a block finds with one of its own parameters while it is being built. The compiler
// turns it into a DiagramError located at that parameter (or at the block when it was defaulted).
class ParamError : public std::runtime_error {
 public:
  ParamError(std::string param, std::string message)
      : std::runtime_error(message), param_(std::move(param)) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

// The run failed after it started (exit status 1): a solver failure, a Stop block with fail: true.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(double time_sec, std::string message)
      : std::runtime_error(message), time_sec_(time_sec) {}
  double time_sec() const { return time_sec_; }

 private:
  double time_sec_;
};

}  // namespace wiresim
