// Blocks are immutable during a run (engine/block.h): every run-time call is const, and what a
// run changes lives in the block's run data. The compiler proves it for ordinary members; the
// two ways around it are `mutable` members and const_cast, which no file of blocks/ (nor the
// structural blocks) may use. This test reads the sources, without comments and literals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace wiresim {
namespace {

// `text` with comments, string and character literals blanked (line breaks kept).
std::string CodeOnly(const std::string& text) {
  std::string out = text;
  enum { kCode, kLine, kBlock, kString, kChar } state = kCode;
  for (size_t i = 0; i < out.size(); ++i) {
    const char c = out[i], next = i + 1 < out.size() ? out[i + 1] : '\0';
    switch (state) {
      case kCode:
        if (c == '/' && next == '/') state = kLine;
        if (c == '/' && next == '*') state = kBlock;
        if (c == '"') state = kString;
        if (c == '\'') state = kChar;
        if (state != kCode) out[i] = ' ';
        continue;
      case kLine:
        if (c == '\n') state = kCode;
        break;
      case kBlock:
        if (c == '*' && next == '/') {
          out[i + 1] = ' ';
          ++i;
          state = kCode;
        }
        break;
      case kString:
      case kChar:
        if (c == '\\') {
          out[i] = ' ';
          ++i;
        } else if (c == (state == kString ? '"' : '\'')) {
          state = kCode;
        }
        break;
    }
    if (i < out.size() && out[i] != '\n') out[i] = ' ';
  }
  return out;
}

std::vector<std::filesystem::path> BlockSources() {
  const std::filesystem::path root(WIRESIM_SOURCE_DIR);
  std::vector<std::filesystem::path> files = {root / "engine" / "structural_blocks.cc"};
  for (const auto& entry : std::filesystem::directory_iterator(root / "blocks")) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".cc" || ext == ".h") files.push_back(entry.path());
  }
  return files;
}

TEST(BlockConst, CodeOnlyBlanksCommentsAndLiterals) {
  const std::string text = "a // mutable\nb = \"const_cast\\\" mutable\"; /* mutable */ c = 'x';";
  const std::string code = CodeOnly(text);
  EXPECT_EQ(code.size(), text.size());
  EXPECT_EQ(code.find("mutable"), std::string::npos);
  EXPECT_EQ(code.find("const_cast"), std::string::npos);
  EXPECT_EQ(code.find('x'), std::string::npos);
  EXPECT_NE(code.find("b = "), std::string::npos);
  EXPECT_NE(code.find("c = "), std::string::npos);
  EXPECT_NE(code.find(';'), std::string::npos);
  EXPECT_EQ(CodeOnly("mutable int n;"), "mutable int n;");
}

TEST(BlockConst, NoBlockDeclaresAMutableMemberOrCastsConstAway) {
  const std::regex forbidden(R"(\b(mutable|const_cast)\b)");
  const std::vector<std::filesystem::path> files = BlockSources();
  ASSERT_GT(files.size(), 10u);
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    std::istringstream code(CodeOnly(text.str()));
    std::string line;
    for (int number = 1; std::getline(code, line); ++number) {
      std::smatch m;
      if (std::regex_search(line, m, forbidden))
        ADD_FAILURE() << file.string() << ":" << number << ": '" << m[1]
                      << "': a block keeps what a run changes in its run data "
                         "(Block::NewRunData), not in itself";
    }
  }
}

}  // namespace
}  // namespace wiresim
