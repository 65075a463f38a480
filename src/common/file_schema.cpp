#include "common/file_schema.hpp"

namespace ms {

const char* face_name(LifterFace f) {
    switch (f) {
    case LifterFace::FF:
        return "FF";
    case LifterFace::BF:
        return "BF";
    case LifterFace::TF:
        return "TF";
    case LifterFace::AL:
        return "AL";
    }
    return "?";
}

const char* face_long_name(LifterFace f) {
    switch (f) {
    case LifterFace::FF:
        return "front face";
    case LifterFace::BF:
        return "back face";
    case LifterFace::TF:
        return "top face";
    case LifterFace::AL:
        return "adjacent liner";
    }
    return "?";
}

namespace schema {

std::string sheet_column(const std::string& sensor, LifterFace f, const std::string& component) {
    return sensor + "_" + face_name(f) + "_" + component;
}

std::vector<std::string> signals_columns(const std::vector<std::string>& sensor_names) {
    std::vector<std::string> c(kSignalsLead.begin(), kSignalsLead.end());
    for (const auto& s : sensor_names)
        for (LifterFace f : kSheetOrder)
            for (const char* comp : kSheetComponents)
                c.push_back(sheet_column(s, f, comp));
    c.insert(c.end(), kSignalsTrail.begin(), kSignalsTrail.end());
    return c;
}

std::vector<std::string> groups_columns(const std::vector<std::string>& group_names) {
    std::vector<std::string> c{"t_s"};
    for (const auto& g : group_names)
        for (const char* s : kGroupSuffixes)
            c.push_back(g + s);
    return c;
}

nlohmann::json schema_json() {
    nlohmann::json faces = nlohmann::json::array();
    for (LifterFace f : kSheetOrder)
        faces.push_back({{"name", face_name(f)}, {"long_name", face_long_name(f)}});
    nlohmann::json paper = nlohmann::json::array();
    for (LifterFace f : kPaperFaceOrder)
        paper.push_back(face_name(f));
    return {
        {"faces", faces},
        {"faces_paper_order", paper},
        {"signals",
         {{"lead", kSignalsLead},
          {"sheet_column", "{sensor}_{face}_{component}"},
          {"sheet_components", kSheetComponents},
          {"trail", kSignalsTrail}}},
        {"groups", {{"lead", {"t_s"}}, {"group_column", "{group}{suffix}"}, {"suffixes", kGroupSuffixes}}},
        {"sweep_summary", {{"columns", kSummaryColumns}}}};
}

} // namespace schema
} // namespace ms
