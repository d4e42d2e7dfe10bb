// The fast path of ParseYaml: libyaml's events into the same tree yaml-cpp's give (see
// engine/yaml_parsers.h for what it takes and why).
#include <yaml.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "engine/yaml_parsers.h"
#include "engine/yaml_tree_builder.h"

namespace wiresim {

namespace {

// Deeper documents go to yaml-cpp, whose depth guard (500 levels) words the error.
constexpr int kMaxFastDepth = 100;

// Printable ASCII, spaces, tabs and newlines only. libyaml counts columns in characters and
// yaml-cpp in bytes, so UTF-8 text (and a byte-order mark) would move every column after it;
// a carriage return, a NUL byte or another control character is left to yaml-cpp's rules.
bool IsPlainAsciiText(const std::string& text) {
  for (unsigned char c : text)
    if ((c < 0x20 && c != '\n' && c != '\t') || c >= 0x7f) return false;
  return true;
}

// A last line of only blanks and no newline after it: there the parsers end a folded scalar
// differently (yaml-cpp keeps a trailing space).
bool EndsInBlanksWithoutNewline(const std::string& text) {
  const size_t last_newline = text.rfind('\n');
  const size_t tail = last_newline == std::string::npos ? 0 : last_newline + 1;
  return tail < text.size() && text.find_first_not_of(" \t", tail) == std::string::npos;
}

// libyaml's parser and its current event, freed on every path out.
class LibyamlEvents {
 public:
  explicit LibyamlEvents(const std::string& text) {
    yaml_parser_initialize(&parser_);
    yaml_parser_set_input_string(&parser_, reinterpret_cast<const unsigned char*>(text.data()),
                                 text.size());
  }
  ~LibyamlEvents() {
    if (have_event_) yaml_event_delete(&event_);
    yaml_parser_delete(&parser_);
  }
  LibyamlEvents(const LibyamlEvents&) = delete;
  LibyamlEvents& operator=(const LibyamlEvents&) = delete;

  // The next event, or null when libyaml finds the text malformed.
  const yaml_event_t* Next() {
    if (have_event_) yaml_event_delete(&event_);
    have_event_ = yaml_parser_parse(&parser_, &event_) != 0;
    return have_event_ ? &event_ : nullptr;
  }

 private:
  yaml_parser_t parser_;
  yaml_event_t event_;
  bool have_event_ = false;
};

int Line(const yaml_mark_t& m) { return static_cast<int>(m.line) + 1; }
int Column(const yaml_mark_t& m) { return static_cast<int>(m.column) + 1; }

bool IsNullText(const std::string& s) {
  return s == "~" || s == "null" || s == "Null" || s == "NULL";
}

// One scalar into the tree; false when it is outside the fast path. A value left out
// (`key:` and nothing) is a zero-width scalar, which libyaml locates after the colon and
// yaml-cpp at the next token: yaml-cpp places it.
bool FeedScalar(const yaml_event_t& e, TreeBuilder& builder) {
  const auto& s = e.data.scalar;
  if (s.anchor != nullptr || s.tag != nullptr) return false;
  if (e.start_mark.index == e.end_mark.index) return false;
  std::string value(reinterpret_cast<const char*>(s.value), s.length);
  if (s.style == YAML_PLAIN_SCALAR_STYLE) {
    // yaml-cpp refuses a '?' inside a plain scalar of a flow collection ({type: A?b}), where
    // libyaml reads it as text.
    if (value.find('?') != std::string::npos) return false;
    // yaml-cpp reports a plain ~ or null as a null node, in a key's place too (an error there).
    if (IsNullText(value))
      builder.OnNull(Line(e.start_mark), Column(e.start_mark), "");
    else
      builder.OnScalar(Line(e.start_mark), Column(e.start_mark), false, "", std::move(value));
    return true;
  }
  builder.OnScalar(Line(e.start_mark), Column(e.start_mark), true, "", std::move(value));
  return true;
}

// One event into the tree; false when the document is outside the fast path.
bool Feed(const yaml_event_t& e, TreeBuilder& builder, int& depth, int& documents) {
  switch (e.type) {
    case YAML_STREAM_START_EVENT:
    case YAML_STREAM_END_EVENT:
      return true;
    case YAML_DOCUMENT_START_EVENT: {
      const auto& d = e.data.document_start;
      return ++documents == 1 && d.implicit && d.version_directive == nullptr &&
             d.tag_directives.start == d.tag_directives.end;
    }
    case YAML_DOCUMENT_END_EVENT:
      return e.data.document_end.implicit != 0;
    case YAML_SCALAR_EVENT:
      return FeedScalar(e, builder);
    case YAML_SEQUENCE_START_EVENT:
      if (e.data.sequence_start.anchor != nullptr || e.data.sequence_start.tag != nullptr ||
          ++depth > kMaxFastDepth)
        return false;
      builder.OnSequenceStart(Line(e.start_mark), Column(e.start_mark), "");
      return true;
    case YAML_MAPPING_START_EVENT:
      if (e.data.mapping_start.anchor != nullptr || e.data.mapping_start.tag != nullptr ||
          ++depth > kMaxFastDepth)
        return false;
      builder.OnMapStart(Line(e.start_mark), Column(e.start_mark), "");
      return true;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
      --depth;
      builder.OnCollectionEnd();
      return true;
    default:  // aliases
      return false;
  }
}

}  // namespace

std::optional<YNode> ParseYamlFast(const std::string& text, const std::string& file_name) {
  if (!IsPlainAsciiText(text) || EndsInBlanksWithoutNewline(text)) return std::nullopt;
  LibyamlEvents events(text);
  TreeBuilder builder(file_name);
  int depth = 0, documents = 0;
  size_t read_to = 0;  // the text before this is checked
  try {
    while (true) {
      const yaml_event_t* e = events.Next();
      if (e == nullptr) return std::nullopt;
      // yaml-cpp refuses '?' where libyaml reads an explicit key ({?a: 1}): any '?' between
      // two events (or in a comment there) leaves the document to yaml-cpp.
      const size_t start = e->start_mark.index;
      if (start > read_to && std::memchr(text.data() + read_to, '?', start - read_to) != nullptr)
        return std::nullopt;
      read_to = std::max(read_to, static_cast<size_t>(e->end_mark.index));
      if (!Feed(*e, builder, depth, documents)) return std::nullopt;
      if (e->type == YAML_STREAM_END_EVENT) break;
    }
  } catch (const DiagramError&) {
    return std::nullopt;  // a duplicate key, a merge key...: yaml-cpp words the error
  }
  if (documents == 0) return YNode::Null({file_name, 1, 1});
  return builder.TakeRoot();
}

}  // namespace wiresim
