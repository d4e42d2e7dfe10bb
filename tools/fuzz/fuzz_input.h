// What both fuzz targets do with an input before their own work, written once: a scratch
// directory holding copies of the repository's diagrams (so that a Subsystem entry can name
// one of them, or the input itself: an include cycle), the input written into it, its leading
// "#set NAME=VALUE" lines (YAML comments, so the rest parses as written) taken as --set
// arguments, and what `wiresim check` and `wiresim graph` would print of a compiled input.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/compiled_diagram.h"
#include "engine/compiler.h"
#include "engine/diagnostics.h"
#include "tools/cli/inspect_text.h"

namespace wiresim::fuzz {

// A fresh directory in the system's temporary directory ($TMPDIR honoured) with copies of
// `diagrams`/*.yaml, removed at exit. Aborts when it cannot be made (nothing could be fuzzed).
inline std::string MakeScratchDir(const std::string& prefix,
                                  const std::filesystem::path& diagrams) {
  static std::string dir;  // static: the exit handler removes it
  std::string tmpl = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(tmpl.data()) == nullptr) std::abort();
  dir = tmpl;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(diagrams, ec)) {
    if (entry.path().extension() != ".yaml") continue;
    std::filesystem::copy_file(entry.path(), std::filesystem::path(dir) / entry.path().filename(),
                               std::filesystem::copy_options::overwrite_existing, ec);
  }
  std::atexit([] {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  });
  return dir;
}

// The input's leading "#set NAME=VALUE" lines, as --set arguments.
inline std::vector<std::string> SetLines(const std::string& text) {
  std::vector<std::string> sets;
  size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0) {
    size_t end = text.find('\n', pos);
    sets.push_back(
        text.substr(pos + 5, end == std::string::npos ? std::string::npos : end - pos - 5));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return sets;
}

inline void WriteInput(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) std::abort();
}

// Everything `wiresim check` and `wiresim graph` compute from a compiled diagram (their
// validation may throw DiagramError, as it does in the commands).
inline void InspectLikeTheCli(const CompiledDiagram& cd, const std::string& path) {
  cli::ValidateForInspection(cd);
  const std::string report = cli::CheckReport(cd, path);
  const std::string dot = cli::DiagramDot(cd);
  if (report.empty() || dot.empty()) std::abort();  // both always print a header
}

// One fuzz input, as both targets take it: written to `path`, compiled with its "#set" lines as
// --set arguments, shown as `check` and `graph` show it, then handed to `then` (the run phase,
// or nothing). A DiagramError is the expected answer to a bad diagram, and formatting its
// message must work too; any other exception escapes to libFuzzer, which reports it.
template <typename Then>
void CompileAndInspect(const std::string& path, const std::string& text, Then then) {
  CompileOptions options;
  options.sets = SetLines(text);
  WriteInput(path, text);
  try {
    auto cd = CompileDiagramFile(path, options);
    InspectLikeTheCli(*cd, path);
    then(*cd);
  } catch (const DiagramError& e) {
    std::string message = e.what();
    (void)message;
  }
}

}  // namespace wiresim::fuzz
