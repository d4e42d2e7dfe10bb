// `wiresim linearize` and `wiresim lqr`.
#include <iostream>

#include "tools/cli/commands.h"

namespace wiresim::cli {

int Linearize(const std::string&, const std::vector<std::string>&, bool) {
  std::cerr << "wiresim: error: linearize is not available in this build yet\n";
  return 2;
}

int Lqr(const std::vector<std::string>&) {
  std::cerr << "wiresim: error: lqr is not available in this build yet\n";
  return 2;
}

}  // namespace wiresim::cli
