// DESIGN.md: short functions that read like the thesis's algorithm boxes; none over 80 lines
// (issue 25), the tests excepted. The scan (tests/function_scan.h) first on known snippets, then
// over every source folder of the project.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/function_scan.h"

namespace vwc::tests {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxFunctionLines = 80;  // issue 25: no function in the project over 80 lines

std::vector<std::string> Names(const std::vector<FunctionSpan>& spans) {
  std::vector<std::string> names;
  for (const FunctionSpan& s : spans) names.push_back(s.name);
  return names;
}

TEST(FunctionScan, MeasuresAFunctionFromItsParameterListToItsLastBrace) {
  const std::vector<FunctionSpan> spans = FunctionSpans(
      "int Add(int a,\n"
      "        int b) {\n"
      "  return a + b;\n"
      "}\n");
  ASSERT_EQ(spans.size(), 1u);  // one function
  EXPECT_EQ(spans[0].name, "Add");
  EXPECT_EQ(spans[0].first_line, 1);  // the line of its parameter list
  EXPECT_EQ(spans[0].Lines(), 4);     // lines 1 to 4
}

TEST(FunctionScan, CountsLambdasAndSkipsBlocks) {
  const std::vector<FunctionSpan> spans = FunctionSpans(
      "namespace a {\n"
      "struct S {\n"
      "  int Get() const { return 1; }\n"
      "};\n"
      "void Outer(std::vector<int>& v) {\n"
      "  if (v.empty()) {\n"
      "    for (int& x : v) { x = 0; }\n"
      "  }\n"
      "  std::sort(v.begin(), v.end(), [](int l, int r) -> bool {\n"
      "    return l < r;\n"
      "  });\n"
      "  auto f = [&] { return v.size(); };\n"
      "  int table[2]{1, 2};\n"
      "  switch (v.size()) { default: break; }\n"
      "  try { f(); } catch (...) { }\n"
      "}\n"
      "}  // namespace a\n");
  // the method, the two lambdas and Outer, in the order they close; no namespace, struct, if,
  // for, array, switch, try or catch
  EXPECT_EQ(Names(spans), (std::vector<std::string>{"Get", "lambda", "lambda", "Outer"}));
  EXPECT_EQ(spans[1].Lines(), 3);   // the sort's lambda: lines 9 to 11
  EXPECT_EQ(spans[3].Lines(), 12);  // Outer: lines 5 to 16
}

TEST(FunctionScan, IgnoresBracesInCommentsStringsAndCharacters) {
  const std::vector<FunctionSpan> spans = FunctionSpans(
      "#define OPEN {\n"
      "void F() {  // }\n"
      "  const char* s = \"}\\\"}\";\n"
      "  char c = '{';\n"
      "  auto r = R\"x(}\")x\";\n"
      "  /* } */ int n = 1'000;\n"
      "}\n"
      "void G() {}\n");
  EXPECT_EQ(Names(spans), (std::vector<std::string>{"F", "G"}));  // the two functions
  EXPECT_EQ(spans[0].Lines(), 6);                                 // F: lines 2 to 7
}

TEST(FunctionScan, NamesConstructorsOperatorsAndQualifiedFunctions) {
  const std::vector<FunctionSpan> spans = FunctionSpans(
      "Engine::Engine(int a)\n"
      "    : a_(a),\n"
      "      b_{a} {\n"
      "}\n"
      "Engine::~Engine() noexcept(true) {}\n"
      "bool operator==(const A& l, const A& r) { return l.x == r.x; }\n"
      "int& V::operator[](int i) { return x[i]; }\n"
      "auto Engine::Latest() const -> std::shared_ptr<const S> { return s_; }\n");
  // every one a function, the constructor's span from its parameter list (line 1 to 4)
  EXPECT_EQ(Names(spans),
            (std::vector<std::string>{"Engine::Engine", "Engine::~Engine",
                                      "operator==", "V::operator[]", "Engine::Latest"}));
  EXPECT_EQ(spans[0].Lines(), 4);
}

// The project's own sources: every folder but tests/, hidden ones and build trees.
std::vector<fs::path> ProjectSources() {
  std::vector<fs::path> files;
  for (const auto& top : fs::directory_iterator(VWC_SOURCE_DIR)) {
    const std::string name = top.path().filename().string();
    if (!top.is_directory() || name == "tests" || name.starts_with(".") ||
        fs::exists(top.path() / "CMakeCache.txt"))
      continue;
    for (const auto& entry : fs::recursive_directory_iterator(top.path())) {
      const std::string ext = entry.path().extension().string();
      if (entry.is_regular_file() && (ext == ".cpp" || ext == ".h" || ext == ".cc"))
        files.push_back(entry.path());
    }
  }
  return files;
}

TEST(FunctionLength, NoFunctionOfTheProjectIsOver80Lines) {
  int functions = 0;
  const std::vector<fs::path> files = ProjectSources();
  for (const fs::path& file : files) {
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    for (const FunctionSpan& s : FunctionSpans(text.str())) {
      ++functions;
      EXPECT_LE(s.Lines(), kMaxFunctionLines)
          << fs::relative(file, VWC_SOURCE_DIR).string() << ":" << s.first_line << ": " << s.name
          << " is " << s.Lines() << " lines; split it into steps named after what they do";
    }
  }
  // the scan saw the project: core, scenes, renderer, eval and sim hold hundreds of files and
  // over a thousand functions
  EXPECT_GT(files.size(), 100u);
  EXPECT_GT(functions, 1000);
}

}  // namespace
}  // namespace vwc::tests
