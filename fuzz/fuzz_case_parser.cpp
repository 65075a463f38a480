// libFuzzer target: io::parse_case on arbitrary text. The first line may
// carry command-line overrides ("#set key=value;key=value"), so the fuzzer
// also reaches apply_toml_override and the "command line" error paths.
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "io/case_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<ms::io::Override> overrides;
    if (text.rfind("#set ", 0) == 0) {
        const std::size_t nl = text.find('\n');
        const std::string spec = text.substr(5, nl == std::string::npos ? std::string::npos : nl - 5);
        std::size_t start = 0;
        while (start <= spec.size() && overrides.size() < 4) {
            const std::size_t semi = spec.find(';', start);
            const std::string item =
                spec.substr(start, semi == std::string::npos ? std::string::npos : semi - start);
            if (const std::size_t eq = item.find('='); eq != std::string::npos)
                overrides.emplace_back(item.substr(0, eq), item.substr(eq + 1));
            if (semi == std::string::npos) break;
            start = semi + 1;
        }
    }
    ms::fuzz::expect_only_ms_errors([&] {
        const ms::io::CaseSpec c = ms::io::parse_case(text, "/tmp/fuzz/case.toml", overrides);
        // A case that parses must resolve and parse back (the run folder's case.resolved.toml).
        const std::string resolved = ms::io::resolved_toml(c);
        const ms::io::CaseSpec back = ms::io::parse_case(resolved, "/tmp/fuzz/case.toml");
        if (ms::io::resolved_toml(back) != resolved) {
            std::fprintf(stderr, "resolved case does not round-trip:\n%s\n", resolved.c_str());
            std::abort();
        }
    });
    return 0;
}
