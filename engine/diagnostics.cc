#include "engine/diagnostics.h"

#include <cstdio>

namespace wiresim {

std::string SourceLoc::ToString() const {
  if (file.empty()) return "";
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string Excerpt(const std::string& text, size_t max) {
  std::string out;
  size_t shown = 0;
  for (; shown < text.size() && out.size() < max; ++shown) {
    unsigned char c = static_cast<unsigned char>(text[shown]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  // Never cut a UTF-8 character in two.
  while (shown < text.size() && (static_cast<unsigned char>(text[shown]) & 0xC0) == 0x80)
    out += text[shown++];
  if (shown < text.size()) out += "... (" + std::to_string(text.size()) + " characters)";
  return out;
}

DiagramError::DiagramError(SourceLoc loc, std::string message)
    : std::runtime_error(loc.known() ? loc.ToString() + ": error: " + message
                                     : "error: " + message),
      loc_(std::move(loc)),
      message_(std::move(message)) {}

std::string DiagramError::Formatted() const { return what(); }

}  // namespace wiresim
