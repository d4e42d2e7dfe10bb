// libFuzzer target over the loader and the compiler: the input bytes are a diagram file.
//
// Leading lines "#set NAME=VALUE" (YAML comments, so the rest still parses as written) are also
// given as --set arguments, which exercises the --set parser. The file is written to a scratch
// directory that holds copies of the repository's diagrams, so a Subsystem entry can name one
// of them (or the input itself: an include cycle).
//
// A DiagramError is the expected answer to a bad diagram; any other exception escapes and
// libFuzzer reports it, as it does crashes, sanitizer findings, leaks and timeouts.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/compiler.h"
#include "engine/diagnostics.h"

namespace {

std::string g_dir;   // scratch directory
std::string g_path;  // where each input is written

void CopyDiagrams(const std::filesystem::path& from) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(from, ec)) {
    if (entry.path().extension() != ".yaml") continue;
    std::filesystem::copy_file(entry.path(), std::filesystem::path(g_dir) / entry.path().filename(),
                               std::filesystem::copy_options::overwrite_existing, ec);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // In the system's temporary directory ($TMPDIR honoured), removed at exit.
  std::string tmpl = (std::filesystem::temp_directory_path() / "wiresim-fuzz-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) std::abort();
  g_dir = tmpl;
  CopyDiagrams(std::filesystem::path(WIRESIM_SOURCE_DIR) / "diagrams");
  g_path = g_dir + "/input.yaml";
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(g_dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  wiresim::CompileOptions options;
  size_t pos = 0;
  while (text.compare(pos, 5, "#set ") == 0) {
    size_t end = text.find('\n', pos);
    std::string line =
        text.substr(pos + 5, end == std::string::npos ? std::string::npos : end - pos - 5);
    options.sets.push_back(line);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  {
    std::ofstream out(g_path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) std::abort();
  }
  try {
    auto cd = wiresim::CompileDiagramFile(g_path, options);
    // Touch what the CLI's `check` prints, so that a compiled diagram is looked at whole.
    (void)cd->StateNames();
  } catch (const wiresim::DiagramError& e) {
    // Expected for a bad diagram; formatting the message must work too.
    std::string message = e.what();
    (void)message;
  }
  return 0;
}
