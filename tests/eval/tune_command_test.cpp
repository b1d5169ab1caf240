// `vwc tune` split into parts (`--trials A-B --out DIR`) and `vwc tune merge` (issue 15, label
// gl): the merge writes the single run's files byte for byte, and refuses parts that are not
// every trial of one search once. Without an OpenGL context `vwc tune` exits 1 and the tests
// fail with its message (never skip).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/tune.h"
#include "tests/sim/vwc_process.h"

namespace vwc::eval {
namespace {

namespace fs = std::filesystem;
using sim::ReadAll;
using sim::RunVwc;
using sim::TempDir;

// A small search: 3 scenes, 2 frames, one training and one held-out seed, 4 trials, a base set
// from a params file (its text travels in the parts).
std::string SmallSearch(const fs::path& tmp) {
  std::ofstream(tmp / "base.yaml") << "cph:\n  min_count: 2\n";
  return "tune --scenes thin_poles carpet_far empty_room --frames 2 --train-seeds 1 "
         "--test-seeds 2 --budget 4 --search-seed 3 --jobs 2 --params " +
         (tmp / "base.yaml").string();
}

TEST(TuneCommand, ASplitSearchMergesIntoTheSingleRunsFiles) {
  const fs::path tmp = TempDir("tune_split");
  const std::string search = SmallSearch(tmp);
  const sim::Result single = RunVwc(search + " --out " + (tmp / "single" / "tuned.yaml").string());
  ASSERT_EQ(single.status, 0) << single.output;
  // two parts, the later one first: the order of the parts does not matter
  for (const char* part : {"2-3", "0-1"}) {
    const sim::Result r =
        RunVwc(search + " --trials " + part + " --out " + (tmp / "parts" / part).string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(fs::exists(tmp / "parts" / part / "trials.json")) << part;
  }
  const sim::Result merged = RunVwc("tune merge " + (tmp / "parts" / "2-3").string() + " " +
                                    (tmp / "parts" / "0-1").string() + " --jobs 2 --out " +
                                    (tmp / "merged" / "tuned.yaml").string());
  ASSERT_EQ(merged.status, 0) << merged.output;
  // issue 15: the same parameters file, and the same search record, byte for byte
  const std::string yaml = ReadAll(tmp / "single" / "tuned.yaml");
  EXPECT_FALSE(yaml.empty());
  EXPECT_EQ(ReadAll(tmp / "merged" / "tuned.yaml"), yaml);
  EXPECT_EQ(ReadAll(tmp / "merged" / "tuned.search.json"),
            ReadAll(tmp / "single" / "tuned.search.json"));
  const nlohmann::json j = nlohmann::json::parse(ReadAll(tmp / "merged" / "tuned.search.json"));
  EXPECT_EQ(j["trials"].size(), 4u);                           // --budget 4
  EXPECT_EQ(j["trials"][0]["params"]["cph"]["min_count"], 2);  // trial 0 is base.yaml's set
}

// A part of a search of thin_poles with a budget of `budget`, holding `trials` (each with its
// own draw, or with the CPH threshold of it one higher when `forged`).
void WritePart(const fs::path& dir, int budget, const std::vector<int>& trials,
               bool forged = false) {
  nlohmann::ordered_json part = {{"search",
                                  {{"scenes", {"thin_poles"}},
                                   {"train_seeds", "1-3"},
                                   {"test_seeds", "4-6"},
                                   {"budget", budget},
                                   {"search_seed", 1},
                                   {"frames", 1},
                                   {"params_file", ""},
                                   {"params_text", ""}}},
                                 {"trials", nlohmann::ordered_json::array()}};
  for (int t : trials) {
    // the base set of vwc tune without --params: EvalOptions's pipeline
    TrialResult r{t, TrialParams(EvalOptions{}.pipeline, 1, t), {}, true, 0};
    if (forged) ++r.params.cph.min_count;
    r.train.floor_iou = 0.5;
    part["trials"].push_back(TrialJson(r));
  }
  fs::create_directories(dir);
  std::ofstream(dir / "trials.json") << part.dump();
}

TEST(TuneCommand, MergeRefusesMissingRepeatedForeignAndRedrawnTrials) {
  const fs::path tmp = TempDir("tune_merge_bad");
  WritePart(tmp / "a", 2, {0});
  WritePart(tmp / "b", 3, {1});        // another budget: another search
  WritePart(tmp / "c", 2, {1}, true);  // trial 1 with parameters it never drew
  const std::string out = " --out " + (tmp / "m" / "tuned.yaml").string();
  const auto a = (tmp / "a").string(), b = (tmp / "b").string(), c = (tmp / "c").string();
  // each is one message naming what is wrong (DESIGN.md: bad input, exit 1)
  const struct {
    std::string parts, says;
  } cases[] = {{a, "trial 1 of 2 is in none of the parts"},
               {a + " " + a, "trial 0 again"},
               {a + " " + b, "another search"},
               {a + " " + c, "not the parameters of trial 1"}};
  for (const auto& x : cases) {
    const sim::Result r = RunVwc("tune merge " + x.parts + out);
    EXPECT_EQ(r.status, 1) << x.parts << ": " << r.output;
    EXPECT_NE(r.output.find(x.says), std::string::npos) << r.output;
  }
  // the file, the field and where its value starts: the part is one line, {"search": then the
  // '{' at column 11
  const sim::Result foreign = RunVwc("tune merge " + a + " " + b + out);
  EXPECT_NE(foreign.output.find((tmp / "b" / "trials.json").string() +
                                ":1:11: search: another search than "),
            std::string::npos)
      << foreign.output;
  EXPECT_FALSE(fs::exists(tmp / "m"));  // nothing written
}

}  // namespace
}  // namespace vwc::eval
