// libFuzzer target: report.json as `vwc report merge` and `vwc report compare` read it (eval/
// report.h: ParseJsonText, ReportFromJson, MergeReports, WithoutTiming). Every input must be read
// or end in an InputError (merge: a runtime_error for a report that is no whole sweep); what is
// read is merged, as the one shard of its sweep, and written as merge writes it.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "core/input/input_checks.h"
#include "core/input/json_file.h"
#include "eval/report.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const std::filesystem::path file = "report.json";
    const nlohmann::ordered_json j = vwc::input::ParseJsonText(text, file);
    // compare: the documents without their recorded times
    const nlohmann::ordered_json untimed = vwc::eval::WithoutTiming(j);
    if (untimed != vwc::eval::WithoutTiming(untimed)) __builtin_trap();
    // merge: the report read with its text (field positions, as ReadReport), merged as the
    // one shard of its sweep, and the merged report's JSON as merge writes it
    const vwc::eval::Report report =
        vwc::eval::ReportFromJson(vwc::input::OrderedJsonIn(j, file, text));
    (void)vwc::eval::ToJson(vwc::eval::MergeReports({report})).dump();
  } catch (const vwc::input::InputError&) {
  } catch (const std::runtime_error& e) {
    // MergeReports' own refusals (eval/report_merge.cpp); anything else is a finding
    if (std::string_view(e.what()).substr(0, 13) != "report merge:") throw;
  }
  return 0;
}
