// libFuzzer target: io::read_csv (the reader of the simulation's own CSV
// outputs, used on resume) and truncate_csv_after on arbitrary bytes.
#include "fuzz_util.hpp"
#include "io/csv_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = ms::fuzz::scratch_path(".csv");
    ms::fuzz::write_bytes(path, data, size);
    ms::fuzz::expect_only_ms_errors([&] {
        const ms::io::CsvTable t = ms::io::read_csv(path);
        for (const auto& col : t.data)
            if (col.size() != t.rows()) std::abort();
        const std::size_t kept = ms::io::truncate_csv_after(path, 0.5);
        if (kept > t.rows()) std::abort();
        if (ms::io::read_csv(path).rows() != kept) std::abort(); // the cut keeps exactly those rows
    });
    return 0;
}
