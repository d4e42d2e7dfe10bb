// The located YAML tree: compact lists of plain scalars read back exactly as a node per item.
#include "engine/yaml_tree.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/yaml_parsers.h"
#include "tests/test_util.h"

namespace wiresim {
namespace {

// Every field of a node and its subtree, one line per node, for comparing two trees.
std::string Dump(const YNode& n, int depth = 0) {
  std::string s(static_cast<size_t>(depth) * 2, ' ');
  s += std::to_string(static_cast<int>(n.kind())) + " " + n.loc().ToString() +
       (n.quoted() ? " q " : " p ") + n.scalar() + "\n";
  for (size_t i = 0; i < n.keys().size(); ++i) {
    s += Dump(n.keys()[i], depth + 1);
    s += Dump(n.items()[i], depth + 1);
  }
  if (n.is_sequence())
    for (const YNode& item : n.items()) s += Dump(item, depth + 1);
  return s;
}

TEST(YamlTree, PlainScalarListIsCompactAndReadsAsNodes) {
  YNode root = ParseYaml("a: [1, 2.5, -3e2, abc, .inf]\nb:\n  - x\n  - 7\n", "f.yaml");
  const YNode& a = *root.Find("a");
  ASSERT_TRUE(a.is_compact());
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a.item(2).scalar(), "-3e2");
  EXPECT_EQ(a.item(2).loc().ToString(), "f.yaml:1:13");
  EXPECT_FALSE(a.item(3).quoted());
  EXPECT_TRUE(a.item(3).is_scalar());
  // items() builds the same nodes as item(i), once.
  ASSERT_EQ(a.items().size(), 5u);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(Dump(a.items()[i]), Dump(a.item(i)));
  EXPECT_EQ(&a.items(), &a.items());
  const YNode& b = *root.Find("b");
  ASSERT_TRUE(b.is_compact());
  EXPECT_EQ(b.item(1).loc().ToString(), "f.yaml:4:5");
  int visited = 0;
  b.ForEachItem([&](const YNode& item) { visited += item.is_scalar(); });
  EXPECT_EQ(visited, 2);
}

TEST(YamlTree, ListWithAnyOtherItemKeepsANodePerItem) {
  // A quoted item, a null, a nested list, an anchor: a node each, exactly where written.
  YNode root = ParseYaml(
      "q: [1, \"2\", 3]\nn: [1, ~, 3]\nl: [1, [2], 3]\nm: [1, {x: 2}]\nan: [1, &k 2, *k]\n"
      "late: [1, 2, 'three']\n",
      "f.yaml");
  for (const char* key : {"q", "n", "l", "m", "an", "late"}) {
    const YNode& list = *root.Find(key);
    EXPECT_FALSE(list.is_compact()) << key;
  }
  EXPECT_TRUE(root.Find("q")->items()[1].quoted());
  EXPECT_EQ(root.Find("q")->items()[2].loc().ToString(), "f.yaml:1:13");
  EXPECT_TRUE(root.Find("n")->items()[1].is_null());
  EXPECT_EQ(root.Find("an")->items()[2].scalar(), "2");
  const YNode& late = *root.Find("late");
  ASSERT_EQ(late.size(), 3u);
  EXPECT_EQ(late.items()[0].loc().ToString(), "f.yaml:6:8");
  EXPECT_EQ(late.items()[1].scalar(), "2");
  EXPECT_TRUE(late.items()[2].quoted());
}

TEST(YamlTree, CompactListsSurviveAliasesCopiesAndAppend) {
  YNode root = ParseYaml("a: &x [1, 2]\nb: *x\nc: [[1, 2], [3, 4]]\n", "f.yaml");
  EXPECT_EQ(Dump(*root.Find("a")), Dump(*root.Find("b")));
  const YNode& c = *root.Find("c");
  EXPECT_FALSE(c.is_compact());
  EXPECT_TRUE(c.items()[1].is_compact());
  EXPECT_EQ(c.items()[1].item(0).loc().ToString(), "f.yaml:3:14");
  YNode copy = *root.Find("a");
  copy.Append(YNode::Scalar("3", true, {"g.yaml", 9, 9}));
  EXPECT_FALSE(copy.is_compact());
  ASSERT_EQ(copy.size(), 3u);
  EXPECT_EQ(copy.items()[0].loc().ToString(), "f.yaml:1:8");
  EXPECT_EQ(copy.items()[2].loc().ToString(), "g.yaml:9:9");
  EXPECT_EQ(root.Find("a")->size(), 2u);  // the original is untouched
}

TEST(YamlTree, NodesShareOneCopyOfTheirFileName) {
  YNode root = ParseYaml("a: 1\nb: [x]\n", "a/rather/long/directory/name/diagram.yaml");
  EXPECT_EQ(root.Find("a")->loc().file, "a/rather/long/directory/name/diagram.yaml");
  EXPECT_EQ(YNode::InternFileName("a/rather/long/directory/name/diagram.yaml"),
            YNode::InternFileName(std::string("a/rather/long/directory/name/") + "diagram.yaml"));
  EXPECT_EQ(YNode::InternFileName(""), nullptr);
  EXPECT_EQ(YNode::Null({}).loc().ToString(), SourceLoc{}.ToString());
}

// What the fast path takes, it reads as yaml-cpp does: the same nodes at the same places.
void ExpectSameTreeAsYamlCpp(const std::string& text, bool fast_expected = true) {
  std::optional<YNode> fast = ParseYamlFast(text, "f.yaml");
  EXPECT_EQ(fast.has_value(), fast_expected) << text;
  if (!fast) return;
  YNode reference = ParseYamlWithYamlCpp(text, "f.yaml");
  EXPECT_EQ(Dump(*fast), Dump(reference)) << text;
}

TEST(YamlTree, FastPathReadsEveryDiagramOfTheRepositoryAsYamlCppDoes) {
  namespace fs = std::filesystem;
  int files = 0;
  for (const char* dir : {"diagrams", "tests/diagrams", "tools/fuzz/corpus", "docs"}) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(WIRESIM_SOURCE_DIR) / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      std::string text = testing::ReadAll(entry.path().string());
      std::optional<YNode> fast = ParseYamlFast(text, "f.yaml");
      if (!fast) continue;  // outside the fast path: read by yaml-cpp alone
      ++files;
      EXPECT_EQ(Dump(*fast), Dump(ParseYamlWithYamlCpp(text, "f.yaml"))) << entry.path();
    }
  }
  EXPECT_GT(files, 40);
}

TEST(YamlTree, FastPathReadsTheCornersOfTheSyntaxAsYamlCppDoes) {
  const std::vector<std::string> same = {
      "",
      "# only a comment\n",
      "a: 1\n",
      "a: 1",
      "scalar",
      "- 1\n- 2\n",
      "a:\n- 1\n- [2, 3]\nb: {c: d, e: [f]}\n",
      "a:\n  b:\n    c: ~\n  d: null\ne: NULL\n",
      R"(a: 'single ''quoted'''
b: "double \t \" \x41 \u00e9 \\ \/"
)",
      "a: |\n  literal\n   text\n\nb: >-\n  folded\n  text\n\nc: |+\n  kept\n\n",
      "a: plain\n  multi line\n  scalar\nb: [x\n  y, z]\n",
      "a: 1 # comment\n# comment\nb: 2#not a comment\n",
      "a: [1, 2,]\nb: {x: 1,}\n",
      "a: [[1, 2], [3, 4]]\nb: [{c: 1}, {d: 2}]\n",
      "a: -1.5e-3\nb: .inf\nc: -.inf\nd: .nan\ne: 0x1F\nf: 1_000\n",
      "blocks:\n  k: {type: Gain, gain: \"2*pi\"}\n  s: {type: Scope, inputs: [y, u]}\n",
      "a:\n  - b: 1\n    c: 2\n  - d: 3\n",
      "a: {b: {c: {d: [1, {e: f}]}}}\n",
      "a: x:y\nb: http://example.org/a#b\n",
      "a:    spaced    \nb:\ttabbed after the colon\n",
      "'quoted key': 1\n\"other\": 2\n",
      "a: [\"1\", '2', 3]\n",
      "a: true\nb: false\nc: yes\n",
  };
  for (const std::string& text : same) ExpectSameTreeAsYamlCpp(text);
  // Outside the fast path: left to yaml-cpp (whose tree or error it has always been).
  const std::vector<std::string> left = {
      "a: &x 1\nb: *x\n",        // anchors and aliases
      "a: !!str 1\n",            // tags
      "%YAML 1.2\n---\na: 1\n",  // directives
      "---\na: 1\n",             // explicit document markers
      "a: 1\n...\n",
      "a: 1\n---\nb: 2\n",  // several documents
      "a:\nb: 1\n",         // a value left out
      "a: {b: }\n",
      "a: [1, 2\n",                // malformed
      "a: 1\na: 2\n",              // a duplicate key
      "<<: {a: 1}\n",              // a merge key
      "a: \"\xc3\xa9\"\n",         // UTF-8
      "a: 1\r\nb: 2\r\n",          // carriage returns
      "a:\n\tb: 1\n",              // a tab in the indentation
      std::string("a: 1\0\n", 6),  // a NUL byte
      "a: {?b: 1}\n",              // '?', which yaml-cpp refuses in flow collections
      "a: {b: c?d}\n",
      "a: >\n  x\n  ",  // a last line of blanks: yaml-cpp ends the text with a space
      "a: " + std::string(200, '[') + "1" + std::string(200, ']') + "\n",  // deep
  };
  for (const std::string& text : left) ExpectSameTreeAsYamlCpp(text, false);
}

// What is thrown, whichever parser ParseYaml ends in (empty: nothing).
std::string ErrorOf(YNode (*parse)(const std::string&, const std::string&),
                    const std::string& text) {
  try {
    parse(text, "f.yaml");
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlTree, ErrorsAreYamlCppsWhicheverPathReadsTheRest) {
  for (const std::string& text :
       {std::string("a: 1\na: 2\n"), std::string("<<: {a: 1}\n"), std::string("a: [1, 2\n"),
        std::string("a:\n\tb: 1\n"), std::string("null: 1\n")}) {
    const std::string reference = ErrorOf(ParseYamlWithYamlCpp, text);
    EXPECT_FALSE(reference.empty()) << text;
    EXPECT_EQ(ErrorOf(ParseYaml, text), reference) << text;
  }
}

}  // namespace
}  // namespace wiresim
