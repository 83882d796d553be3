// The README's code blocks are the compiled examples: each block introduced by
// "<!-- snippet: FILE TAG -->" must be, line for line, the text of FILE (from the repository
// root) between its two "// [readme: TAG]" marker lines, indentation removed as a whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path << " cannot be read";
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a);
}

// The lines between the markers, less the indentation of the first marker.
std::vector<std::string> Region(const std::vector<std::string>& file, const std::string& tag) {
  const std::string marker = "// [readme: " + tag + "]";
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < file.size(); ++i) {
    if (Trim(file[i]) == marker) at.push_back(i);
  }
  if (at.size() != 2) {
    ADD_FAILURE() << "marker '" << marker << "' found " << at.size() << " times (must be twice)";
    return {};
  }
  const std::size_t indent = file[at[0]].find_first_not_of(' ');
  std::vector<std::string> region;
  for (std::size_t i = at[0] + 1; i < at[1]; ++i) {
    region.push_back(file[i].size() >= indent ? file[i].substr(indent) : Trim(file[i]));
  }
  return region;
}

TEST(ReadmeTest, EverySnippetIsTheCompiledExample) {
  const std::string root = HELIGUARD_SOURCE_DIR;
  const std::vector<std::string> readme = Lines(root + "/README.md");
  int snippets = 0;
  for (std::size_t i = 0; i < readme.size(); ++i) {
    const std::string prefix = "<!-- snippet: ";
    if (readme[i].rfind(prefix, 0) != 0) continue;
    std::istringstream words(readme[i].substr(prefix.size()));
    std::string file, tag, rest;
    words >> file;
    std::getline(words, rest);
    tag = rest.substr(0, rest.find(" -->"));
    tag = Trim(tag);
    SCOPED_TRACE("README.md:" + std::to_string(i + 1) + " " + file + " " + tag);
    ASSERT_LT(i + 1, readme.size());
    ASSERT_EQ(readme[i + 1], "```cpp");
    std::vector<std::string> block;
    std::size_t j = i + 2;
    for (; j < readme.size() && readme[j] != "```"; ++j) block.push_back(readme[j]);
    ASSERT_LT(j, readme.size()) << "unterminated code block";
    EXPECT_EQ(block, Region(Lines(root + "/" + file), tag));
    ++snippets;
  }
  EXPECT_GE(snippets, 4);  // custom_mode's two, climb_mode's two
}

}  // namespace
