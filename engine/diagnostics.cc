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

DiagramError::DiagramError(SourceLoc loc, std::string message, const std::string& formatted)
    : std::runtime_error(formatted), loc_(std::move(loc)), message_(std::move(message)) {}

std::string DiagramError::Formatted() const { return what(); }

namespace {

std::string JoinErrors(const std::vector<DiagramError>& errors, bool more) {
  if (errors.size() == 1 && !more) return errors.front().what();  // as the error alone
  std::string text;
  for (const DiagramError& e : errors) text += std::string(e.what()) + "\n";
  if (more)
    text += "more than " + std::to_string(errors.size()) + " errors; the first " +
            std::to_string(errors.size()) + " are shown (fix them and check again)";
  else
    text += std::to_string(errors.size()) + " errors";
  return text;
}

// The message without the first error's location prefix, which loc() carries.
std::string WithoutFirstLocation(const std::vector<DiagramError>& errors, bool more) {
  std::string text = JoinErrors(errors, more);
  const std::string& first = errors.front().message();
  const size_t at = text.find(first);
  return at == std::string::npos ? text : text.substr(at);
}

}  // namespace

DiagramErrors::DiagramErrors(std::vector<DiagramError> errors, bool more)
    : DiagramError(errors.front().loc(), WithoutFirstLocation(errors, more),
                   JoinErrors(errors, more)),
      errors_(std::move(errors)) {}

void ErrorCollector::Add(const DiagramError& e) {
  if (errors_.size() == kMaxErrors) throw DiagramErrors(errors_, /*more=*/true);
  errors_.push_back(e);
}

void ErrorCollector::Fatal(const DiagramError& e) const {
  std::vector<DiagramError> all = errors_;
  all.push_back(e);
  throw DiagramErrors(std::move(all), false);
}

void ErrorCollector::ThrowIfAny() const {
  if (!errors_.empty()) throw DiagramErrors(errors_, false);
}

}  // namespace wiresim
