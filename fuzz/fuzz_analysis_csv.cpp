// libFuzzer target: the analysis CSV reader (signals, front views, measured
// data) on arbitrary text, then the time-axis checks every signal file gets.
#include "analysis/csv_table.hpp"
#include "analysis/run_analysis.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    ms::fuzz::expect_only_ms_errors([&] {
        const ms::analysis::CsvTable t = ms::analysis::parse_csv(text, "fuzz.csv");
        if (t.data.size() != t.columns.size()) std::abort();
        for (const auto& c : t.data)
            if (c.size() != t.rows()) std::abort();
        for (const auto& [key, value] : t.meta)
            (void)t.meta_number(key, 0.0);
        if (!t.columns.empty()) {
            std::vector<std::string> warnings;
            ms::analysis::check_time_axis(t, t.data[0], warnings);
        }
    });
    return 0;
}
