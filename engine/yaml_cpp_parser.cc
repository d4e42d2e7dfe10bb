#include <sstream>
#include <string>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include "engine/yaml_parsers.h"
#include "engine/yaml_tree_builder.h"

namespace wiresim {

namespace {

// yaml-cpp's events into a TreeBuilder.
class YamlCppEvents : public YAML::EventHandler {
 public:
  explicit YamlCppEvents(TreeBuilder& builder) : b_(builder) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t anchor) override {
    b_.OnNull(m.line + 1, m.column + 1, Anchor(anchor));
  }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t anchor) override {
    b_.OnAlias(m.line + 1, m.column + 1, Anchor(anchor));
  }
  void OnScalar(const YAML::Mark& m, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    // yaml-cpp tags non-plain scalars (quoted, literal, folded) with "!".
    b_.OnScalar(m.line + 1, m.column + 1, tag == "!", Anchor(anchor), value);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    b_.OnSequenceStart(m.line + 1, m.column + 1, Anchor(anchor));
  }
  void OnSequenceEnd() override { b_.OnCollectionEnd(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    b_.OnMapStart(m.line + 1, m.column + 1, Anchor(anchor));
  }
  void OnMapEnd() override { b_.OnCollectionEnd(); }

 private:
  static std::string Anchor(YAML::anchor_t a) { return a == 0 ? std::string() : std::to_string(a); }
  TreeBuilder& b_;
};

// The line and column (1-based) of byte `pos` of `text`.
SourceLoc LocOfByte(const std::string& text, size_t pos, const std::string& file_name) {
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {file_name, line, static_cast<int>(pos - line_start) + 1};
}

// A NUL byte is never YAML; yaml-cpp would print the text around it raw.
void RejectNulBytes(const std::string& text, const std::string& file_name) {
  size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw DiagramError(LocOfByte(text, nul, file_name),
                       "the file holds a NUL byte: not a text file (a binary file, or UTF-16?)");
}

// The first line at or before `last_line` whose indentation holds a tab, or 0. yaml-cpp reports
// a tab in the indentation as "illegal map value" or worse, lines later.
int LineWithTabIndentation(const std::string& text, int last_line) {
  int line = 1;
  size_t start = 0;
  while (start <= text.size() && line <= last_line) {
    size_t i = start;
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) {
      if (text[i] == '\t') return line;
      ++i;
    }
    size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    start = end + 1;
    ++line;
  }
  return 0;
}

// yaml-cpp's messages, in wiresim's words where it has a better one.
DiagramError YamlError(const YAML::Exception& e, const std::string& text,
                       const std::string& file_name) {
  SourceLoc loc{file_name, e.mark.is_null() ? 1 : e.mark.line + 1,
                e.mark.is_null() ? 1 : e.mark.column + 1};
  if (int tab_line = LineWithTabIndentation(text, loc.line); tab_line > 0)
    return DiagramError({file_name, tab_line, 1},
                        "a tab in the indentation: YAML indents with spaces only");
  return DiagramError(loc, "malformed YAML: " + e.msg);
}

}  // namespace

YNode ParseYamlWithYamlCpp(const std::string& text, const std::string& file_name) {
  RejectNulBytes(text, file_name);
  std::istringstream in(text);
  TreeBuilder builder(file_name);
  YamlCppEvents events(builder);
  try {
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(events)) return YNode::Null({file_name, 1, 1});
    YNode root = builder.TakeRoot();
    TreeBuilder extra(file_name);
    YamlCppEvents extra_events(extra);
    if (parser.HandleNextDocument(extra_events))
      throw DiagramError({file_name, 1, 1}, "a diagram file holds one YAML document, not several");
    return root;
  } catch (const YAML::DeepRecursion& e) {
    throw DiagramError(
        {file_name, e.mark.line + 1, e.mark.column + 1},
        "YAML nested too deeply (more than " + std::to_string(e.depth()) + " levels)");
  } catch (const YAML::Exception& e) {
    throw YamlError(e, text, file_name);
  }
}

}  // namespace wiresim
