// `wiresim linearize` and `wiresim lqr`.
#include <iostream>

#include "engine/compiler.h"
#include "engine/value.h"
#include "tools/analysis/linearize.h"
#include "tools/analysis/pid_lqr.h"
#include "tools/cli/commands.h"

namespace wiresim::cli {

int Linearize(const std::string& diagram, const std::vector<std::string>& sets, bool tf) {
  try {
    CompileOptions options;
    options.sets = sets;
    auto cd = CompileDiagramFile(diagram, options);
    analysis::Linearization lin = analysis::LinearizeDiagram(*cd);
    std::cout << analysis::LinearizationYaml(lin, tf);
    return 0;
  } catch (const DiagramError& e) {
    return ReportDiagramError(e);
  } catch (const SimulationError& e) {
    std::cerr << diagram
              << ": error: cannot evaluate the diagram at its initial state: " << e.what() << "\n";
    return 1;
  }
}

int Lqr(const LqrArgs& args) {
  analysis::LqrDesignOptions options = analysis::DefaultPidLqrOptions();
  if (!args.q.empty()) {
    if (args.q.size() != 5) {
      std::cerr << "wiresim: error: --q takes five numbers (x, xdot, theta, thetadot, integral "
                   "of x)\n";
      return 2;
    }
    for (int i = 0; i < 5; ++i) options.q_diag(i) = args.q[i];
  }
  if (args.r) options.r = *args.r;
  try {
    std::cout << analysis::LqrReportYaml(options);
  } catch (const std::exception& e) {
    std::cerr << "wiresim: error: LQR design failed: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace wiresim::cli
