#include "engine/diagnostics.h"

namespace wiresim {

std::string SourceLoc::ToString() const {
  if (file.empty()) return "";
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

DiagramError::DiagramError(SourceLoc loc, std::string message)
    : std::runtime_error(loc.known() ? loc.ToString() + ": error: " + message
                                     : "error: " + message),
      loc_(std::move(loc)),
      message_(std::move(message)) {}

std::string DiagramError::Formatted() const { return what(); }

}  // namespace wiresim
