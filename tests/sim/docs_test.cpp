// The documentation's promises, checked: every relative link of README.md and docs/*.md
// resolves (the file, and a #anchor to one of its headings by GitHub's rule), every subcommand
// of `vwc --help` has a row in the README's commands table, and the README's folders table is
// the source tree (every folder of sources has a row, every row is a folder).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = VWC_SOURCE_DIR;

struct ProseLine {
  int number = 0;    // 1-based line number in the file
  std::string text;  // the line as written
};

// The lines of a Markdown file outside fenced code blocks (``` or ~~~).
std::vector<ProseLine> ProseLines(const fs::path& file) {
  std::istringstream in(ReadAll(file));
  std::vector<ProseLine> lines;
  std::string line;
  bool fenced = false;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::size_t start = line.find_first_not_of(' ');
    const bool fence = start != std::string::npos &&
                       (line.compare(start, 3, "```") == 0 || line.compare(start, 3, "~~~") == 0);
    if (fence) fenced = !fenced;
    if (!fence && !fenced) lines.push_back({n, line});
  }
  return lines;
}

// `line` with every inline code span (`...`, ``...``) replaced by spaces, so that no link is
// read inside code.
std::string WithoutCodeSpans(const std::string& line) {
  std::string out = line;
  std::size_t i = 0;
  while ((i = out.find('`', i)) != std::string::npos) {
    // the opening run of backticks, and the same run closing it
    const std::size_t after = out.find_first_not_of('`', i);
    if (after == std::string::npos) break;  // the line ends in backticks: no span opens
    const std::size_t run = after - i;
    const std::size_t close = out.find(std::string(run, '`'), after);
    if (close == std::string::npos) break;
    std::fill(out.begin() + i + run, out.begin() + close, ' ');
    i = close + run;
  }
  return out;
}

// The code point of the UTF-8 sequence at text[i], advancing i past it.
char32_t NextCodePoint(const std::string& text, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const int extra = lead < 0x80 ? 0 : lead < 0xE0 ? 1 : lead < 0xF0 ? 2 : 3;
  char32_t cp = extra == 0 ? lead : lead & (0x3F >> extra);
  for (int k = 1; k <= extra && i + k < text.size(); ++k) cp = (cp << 6) | (byte(i + k) & 0x3F);
  i += 1 + extra;
  return cp;
}

// Whether GitHub's slug drops a non-ASCII code point: the punctuation and symbol blocks a
// heading here may hold (§, ×, –, →, ≥, ...); letters, digits and marks are kept.
bool IsDroppedSymbol(char32_t cp) {
  const bool latin1_number = cp == 0xB2 || cp == 0xB3 || cp == 0xB9 || (cp >= 0xBC && cp <= 0xBE);
  return (cp >= 0xA0 && cp <= 0xBF && !latin1_number) || cp == 0xD7 || cp == 0xF7 ||
         (cp >= 0x2000 && cp <= 0x206F) || (cp >= 0x2190 && cp <= 0x23FF) ||
         (cp >= 0x25A0 && cp <= 0x27BF);
}

// GitHub's anchor of a heading: lower case; letters, digits, '-' and '_' kept, other
// punctuation and symbols dropped; each space becomes '-' (repeats are not collapsed).
std::string Slug(const std::string& heading) {
  std::string slug;
  for (std::size_t i = 0; i < heading.size();) {
    const std::size_t begin = i;
    const char32_t cp = NextCodePoint(heading, i);
    if (cp >= 0x80) {
      if (!IsDroppedSymbol(cp)) slug += heading.substr(begin, i - begin);
    } else if (std::isalnum(static_cast<int>(cp))) {
      slug += static_cast<char>(std::tolower(static_cast<int>(cp)));
    } else if (cp == ' ' || cp == '-') {
      slug += '-';
    } else if (cp == '_') {
      slug += '_';
    }
  }
  return slug;
}

// The anchors of a Markdown file's headings; a repeated slug gets -1, -2, ... as on GitHub.
std::set<std::string> Anchors(const fs::path& file) {
  static const std::regex heading(R"(^#{1,6} +(.*?)[ #]*$)");
  std::set<std::string> anchors;
  std::map<std::string, int> seen;
  for (const ProseLine& line : ProseLines(file)) {
    std::smatch m;
    if (!std::regex_match(line.text, m, heading)) continue;
    const std::string slug = Slug(m[1].str());  // code spans count: their text is the heading's
    const int repeat = seen[slug]++;
    anchors.insert(repeat == 0 ? slug : slug + "-" + std::to_string(repeat));
  }
  return anchors;
}

struct Link {
  int line = 0;
  std::string target;  // as written: path, path#anchor or #anchor
};

// The relative links and images of a Markdown file: [text](target), ![alt](target), outside
// code; targets with a scheme (https:, mailto:) are not the repository's.
std::vector<Link> RelativeLinks(const fs::path& file) {
  static const std::regex link(R"(!?\[[^\]]*\]\(([^)\s]+)(?:\s+"[^"]*")?\))");
  static const std::regex scheme(R"(^[a-zA-Z][a-zA-Z0-9+.-]*:)");
  std::vector<Link> links;
  for (const ProseLine& line : ProseLines(file)) {
    const std::string text = WithoutCodeSpans(line.text);
    for (std::sregex_iterator it(text.begin(), text.end(), link), end; it != end; ++it) {
      const std::string target = (*it)[1].str();
      if (!std::regex_search(target, scheme)) links.push_back({line.number, target});
    }
  }
  return links;
}

// README.md and every docs/*.md, the pages whose links are checked.
std::vector<fs::path> DocumentationFiles() {
  std::vector<fs::path> files = {kSource / "README.md"};
  for (const auto& entry : fs::directory_iterator(kSource / "docs"))
    if (entry.path().extension() == ".md") files.push_back(entry.path());
  std::sort(files.begin() + 1, files.end());
  return files;
}

// The first cells of the table rows of the README section under `heading` (header row and
// separator left out), code spans kept: the section's own entries.
std::vector<std::string> TableFirstCells(const std::string& heading) {
  std::istringstream in(ReadAll(kSource / "README.md"));
  std::vector<std::string> cells;
  std::string line;
  bool inside = false, header_seen = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) inside = line == "## " + heading;
    if (!inside || line.rfind("|", 0) != 0) continue;
    const std::string cell = line.substr(1, line.find('|', 1) - 1);
    if (cell.find("---") != std::string::npos) continue;  // the separator row
    if (!header_seen) {
      header_seen = true;  // the header row
      continue;
    }
    cells.push_back(cell);
  }
  return cells;
}

// The subcommands `vwc --help` lists (CLI11: the lines under "Subcommands:", two spaces in).
std::vector<std::string> HelpSubcommands() {
  const Result r = RunVwc("--help");
  EXPECT_EQ(r.status, 0) << r.output;
  std::istringstream in(r.output.substr(std::min(r.output.find("Subcommands:"), r.output.size())));
  static const std::regex row(R"(^  ([a-z][a-z0-9-]*)\s.*)");
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, row)) names.push_back(m[1].str());
  }
  return names;
}

// Whether a folder holds (below it, at any depth) a file of the project's sources or docs.
bool HoldsSources(const fs::path& dir) {
  static const std::set<std::string> kinds = {".cpp", ".h", ".cmake", ".sh", ".md", ".py"};
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && kinds.count(entry.path().extension().string())) return true;
  return false;
}

bool IsBuildOrHidden(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.rfind(".", 0) == 0 || name.rfind("build", 0) == 0;
}

// The folders the README's table must list: every top-level folder of sources (not hidden, not a
// build folder), and every folder below one (tests/ aside: its folders mirror the others) that
// holds C++ sources itself: a room such as core/input/ or sim/cli/.
std::set<std::string> SourceFolders() {
  std::set<std::string> folders;
  for (const auto& top : fs::directory_iterator(kSource)) {
    if (!top.is_directory() || IsBuildOrHidden(top.path()) || !HoldsSources(top.path())) continue;
    const std::string name = top.path().filename().string();
    folders.insert(name + "/");
    if (name == "tests") continue;
    for (const auto& entry : fs::recursive_directory_iterator(top.path())) {
      const fs::path ext = entry.path().extension();
      if (entry.is_regular_file() && (ext == ".cpp" || ext == ".h") &&
          entry.path().parent_path() != top.path())
        folders.insert(fs::relative(entry.path().parent_path(), kSource).string() + "/");
    }
  }
  return folders;
}

TEST(GithubSlug, FollowsGithubsAnchorRule) {
  // GitHub's anchors of headings of these pages, as github.com renders them
  EXPECT_EQ(Slug("The `vwc` command"), "the-vwc-command");
  EXPECT_EQ(Slug("Drop-offs and stairs (beyond the thesis)"),
            "drop-offs-and-stairs-beyond-the-thesis");
  EXPECT_EQ(Slug("The §5.1 claims"), "the-51-claims");               // § and . dropped
  EXPECT_EQ(Slug("Goal 1: drops ≥ 0.15 m"), "goal-1-drops--015-m");  // spaces not collapsed
  EXPECT_EQ(Slug("Real recordings (`vwc eval --real`)"), "real-recordings-vwc-eval---real");
}

TEST(Docs, EveryRelativeLinkResolves) {
  int checked = 0;
  for (const fs::path& page : DocumentationFiles()) {
    for (const Link& link : RelativeLinks(page)) {
      ++checked;
      const std::size_t hash = link.target.find('#');
      const std::string path = link.target.substr(0, hash);
      const fs::path target = path.empty() ? page : page.parent_path() / path;
      const std::string where = page.string() + ":" + std::to_string(link.line) + ": ";
      const bool exists = fs::exists(target);
      EXPECT_TRUE(exists) << where << link.target << " does not exist";
      if (!exists || hash == std::string::npos || target.extension() != ".md") continue;
      EXPECT_EQ(Anchors(target).count(link.target.substr(hash + 1)), 1u)
          << where << link.target << ": no such heading in " << target;
    }
  }
  EXPECT_GT(checked, 0);  // the README links to its docs pages at least
}

TEST(Docs, EveryHelpSubcommandIsInTheCommandsTable) {
  std::set<std::string> documented;
  static const std::regex command(R"(`vwc ([a-z][a-z0-9-]*))");
  for (const std::string& cell : TableFirstCells("Commands")) {
    std::smatch m;
    if (std::regex_search(cell, m, command)) documented.insert(m[1].str());
  }
  const std::vector<std::string> help = HelpSubcommands();
  EXPECT_GE(help.size(), 12u) << "vwc --help lists twelve subcommands on main at 99a4baa";
  for (const std::string& name : help)
    EXPECT_EQ(documented.count(name), 1u)
        << "vwc " << name << " is not in README.md's commands table";
}

TEST(Docs, FoldersTableIsTheSourceTree) {
  std::set<std::string> listed;
  static const std::regex folder(R"(^ *`([a-z0-9_/.-]+/)` *$)");
  for (const std::string& cell : TableFirstCells("Folders")) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(cell, m, folder)) << "not a `folder/` cell: " << cell;
    listed.insert(m[1].str());
    EXPECT_TRUE(fs::is_directory(kSource / m[1].str())) << m[1] << " is in the table, not the tree";
  }
  for (const std::string& name : SourceFolders())
    EXPECT_EQ(listed.count(name), 1u) << name << " holds sources but is not in README.md's table";
}

}  // namespace
}  // namespace vwc::sim
