// libFuzzer target over the loader, the compiler, and `wiresim check` and `graph`: the input
// bytes are a diagram file (tools/fuzz/fuzz_input.h: the scratch directory, "#set" lines).
//
// A DiagramError is the expected answer to a bad diagram; any other exception escapes and
// libFuzzer reports it, as it does crashes, sanitizer findings, leaks and timeouts.
#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/compiler.h"
#include "engine/diagnostics.h"
#include "tools/fuzz/fuzz_input.h"

namespace {

std::string g_path;  // where each input is written

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  g_path = wiresim::fuzz::MakeScratchDir("wiresim-fuzz",
                                         std::filesystem::path(WIRESIM_SOURCE_DIR) / "diagrams") +
           "/input.yaml";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  wiresim::fuzz::CompileAndInspect(g_path, std::string(reinterpret_cast<const char*>(data), size),
                                   [](wiresim::CompiledDiagram&) {});
  return 0;
}
