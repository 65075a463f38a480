#include "run/groups_csv.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "run/binary_io.hpp"

namespace fs = std::filesystem;

namespace ms::run {

void GroupsCsv::begin(RunContext& ctx) {
    const std::string path = (fs::path(ctx.dir) / "groups.csv").string();
    const auto columns = io::group_columns(ctx.world.groups);
    if (ctx.resumed)
        csv_.reopen(path, columns, restored_rows_);
    else
        csv_.create(path, io::group_comments(ctx.world.settings()), columns);
}

void GroupsCsv::after_step(RunContext& ctx) {
    const auto& loads = ctx.world.group_loads();
    const std::size_t n = std::min(loads.size(), sum_.size() / 4);
    for (std::size_t g = 0; g < n; ++g) {
        sum_[4 * g] += loads[g].force.x;
        sum_[4 * g + 1] += loads[g].force.y;
        sum_[4 * g + 2] += loads[g].force.z;
        sum_[4 * g + 3] += loads[g].torque_axis;
    }
    ++steps_;
    if (rows_.due(ctx.world.step_count())) hold_row(ctx.world.time());
}

void GroupsCsv::hold_row(double t_s) {
    row_.assign(1 + sum_.size(), 0.0);
    row_[0] = t_s;
    const double inv = steps_ ? 1.0 / static_cast<double>(steps_) : 0.0;
    for (std::size_t i = 0; i < sum_.size(); ++i)
        row_[1 + i] = sum_[i] * inv;
    csv_.hold(row_);
    std::fill(sum_.begin(), sum_.end(), 0.0);
    steps_ = 0;
}

std::string GroupsCsv::discard(RunContext&) {
    const std::size_t dropped = csv_.discard();
    return fmt::format("{} group rows ({} later rows dropped)", csv_.rows(), dropped);
}

void GroupsCsv::finish(RunContext& ctx, nlohmann::json&) {
    if (steps_ > 0) hold_row(ctx.world.time()); // the last partial interval
    csv_.commit();
}

void GroupsCsv::save(std::ostream& o) const {
    put_vec(o, sum_);
    put<std::uint64_t>(o, steps_);
    put<std::uint64_t>(o, csv_.rows());
}

void GroupsCsv::restore(std::istream& i) {
    std::vector<double> s = get_vec(i);
    if (s.size() != sum_.size())
        throw Error(fmt::format("corrupt ({} group sums, this case has {})", s.size(), sum_.size()));
    sum_ = std::move(s);
    steps_ = get<std::uint64_t>(i);
    restored_rows_ = get<std::uint64_t>(i);
}

} // namespace ms::run
