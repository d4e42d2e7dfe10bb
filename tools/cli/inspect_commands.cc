// `wiresim check` and `wiresim graph`: what the compiler made of a diagram.
#include <iostream>

#include "engine/compiler.h"
#include "tools/cli/commands.h"
#include "tools/cli/inspect_text.h"

namespace wiresim::cli {

namespace {

std::unique_ptr<CompiledDiagram> CompileOrReport(const std::string& diagram,
                                                 const std::vector<std::string>& sets,
                                                 int* status) {
  try {
    CompileOptions options;
    options.sets = sets;
    auto cd = CompileDiagramFile(diagram, options);
    ValidateForInspection(*cd);
    return cd;
  } catch (const DiagramError& e) {
    *status = ReportDiagramError(e);
    return nullptr;
  }
}

}  // namespace

int Check(const std::string& diagram, const std::vector<std::string>& sets) {
  int status = 0;
  auto cd = CompileOrReport(diagram, sets, &status);
  if (!cd) return status;
  std::cout << CheckReport(*cd, diagram);
  return 0;
}

int Graph(const std::string& diagram, const std::vector<std::string>& sets) {
  int status = 0;
  auto cd = CompileOrReport(diagram, sets, &status);
  if (!cd) return status;
  std::cout << DiagramDot(*cd);
  return 0;
}

}  // namespace wiresim::cli
