// The files of tools/cli/web/, compiled into the binary (tools/cli/web/embed.cmake) so that
// `wiresim report` writes a page that needs nothing else.
#pragma once

#include <string_view>

namespace wiresim::cli {

// The content of tools/cli/web/NAME ("uplot/uPlot.iife.min.js"); empty when there is none.
std::string_view WebAsset(std::string_view name);

}  // namespace wiresim::cli
