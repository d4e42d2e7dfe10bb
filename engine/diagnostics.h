// Located errors, written the way compilers write them: FILE:LINE:COL: error: MESSAGE.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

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

 protected:
  // For DiagramErrors: `formatted` is the whole text what() returns.
  DiagramError(SourceLoc loc, std::string message, const std::string& formatted);

 private:
  SourceLoc loc_;
  std::string message_;
};

// The independent errors of one pass over a diagram, reported together as compilers do: each
// FILE:LINE:COL: error: MESSAGE on its own line, then "N errors". loc() and the start of
// message() are the first error's, so a caller that shows one error shows the first.
class DiagramErrors : public DiagramError {
 public:
  // `more`: the pass stopped at the limit with errors left unreported.
  DiagramErrors(std::vector<DiagramError> errors, bool more);
  const std::vector<DiagramError>& errors() const { return errors_; }

 private:
  std::vector<DiagramError> errors_;
};

// Collects the independent errors of one pass (unknown types and parameters, bad values and
// connections, width conflicts), up to kMaxErrors; the 21st ends the pass. An error that
// makes what follows meaningless is thrown through Fatal() with those found before it.
class ErrorCollector {
 public:
  static constexpr size_t kMaxErrors = 20;

  // Records `e`; past kMaxErrors, throws the errors collected (with "more" set).
  void Add(const DiagramError& e);
  // The errors collected and then `e`, as one DiagramErrors (a caller that collects lets it
  // through).
  [[noreturn]] void Fatal(const DiagramError& e) const;
  // Throws the errors collected, if any (one alone reads as that error).
  void ThrowIfAny() const;
  bool empty() const { return errors_.empty(); }
  size_t size() const { return errors_.size(); }

 private:
  std::vector<DiagramError> errors_;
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
