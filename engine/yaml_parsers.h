// The two YAML parsers behind ParseYaml (engine/yaml_tree.h).
//
// yaml-cpp is the reference: its scanner costs about 90,000 instructions per line of a diagram
// (77 % of compiling a 100,000-block diagram), and every message about malformed YAML is in its
// words. libyaml (Debian's libyaml-0-2, in C) reads the same documents in a fifth of that. The
// fast path takes only what both parsers are known to read alike: ASCII text, no anchors,
// aliases, tags, directives or explicit document markers, and no error of any kind; anything
// else goes to yaml-cpp, which gives the same tree, or the same error, as it always did.
#pragma once

#include <optional>
#include <string>

#include "engine/yaml_tree.h"

namespace wiresim {

// yaml-cpp: every document, every error (a DiagramError located in `file_name`).
YNode ParseYamlWithYamlCpp(const std::string& text, const std::string& file_name);

// libyaml, for the documents described above; nullopt for any other (never an error).
std::optional<YNode> ParseYamlFast(const std::string& text, const std::string& file_name);

}  // namespace wiresim
