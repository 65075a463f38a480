// CaseSpec -> TOML with every value written out, table by table in the order
// of the key declaration (case_keys.cpp). Numbers use the shortest text that
// reads back to the same double, so parse(resolved) is the same spec bit for
// bit. (toml++'s own writer was tried: it prints 0.1 as 0.10000000000000001
// and sorts the keys, which makes the file harder to read and to diff
// against the case it came from.)
#include <string>

#include "io/case_keys.hpp"
#include "io/case_spec.hpp"

namespace ms::io {
namespace {

struct Out {
    const CaseSpec& c;
    std::string text;
    void table(const std::string& header, const std::string& name, const void* object) {
        text += "\n" + header + "\n" + resolved_lines(name, object, c);
    }
};

} // namespace

std::string resolved_toml(const CaseSpec& c) {
    Out o{c, "# Resolved case: every value millsense used, defaults included.\n# Source: " + c.source_path +
                 "\n"};
    o.table("[simulation]", "simulation", &c.simulation);
    for (const auto& m : c.materials)
        o.table("[[materials]]", "materials", &m);
    for (const auto& in : c.interactions)
        o.table("[[interactions]]", "interactions", &in);
    for (const auto& p : c.particles)
        o.table("[[particles]]", "particles", &p);
    for (const auto& b : c.blocks)
        o.table("[[blocks]]", "blocks", &b);
    for (const auto& w : c.walls) {
        o.table("[[walls]]", "walls", &w);
        o.table("[walls.rotation]", "walls.rotation", &w.rotation);
    }
    o.table("[output]", "output", &c.output);
    if (c.mill) {
        o.table("[mill]", "mill", &*c.mill);
        o.table("[mill.lifter]", "mill.lifter", &*c.mill);
        for (const auto& row : c.mill->geometry.lifter_rows)
            o.table("[[mill.lifter_rows]]", "mill.lifter_rows", &row);
        o.table("[operating]", "operating", &*c.mill);
        for (const auto& comp : c.mill->operating.charge)
            o.table("[[operating.charge]]", "operating.charge", &comp);
        for (const char* t : {"sensors", "schedule", "wear"})
            o.table(std::string("[") + t + "]", t, &*c.mill);
    }
    return o.text;
}

} // namespace ms::io
