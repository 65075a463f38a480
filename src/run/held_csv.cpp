#include "run/held_csv.hpp"

namespace ms::run {

void HeldCsv::create(const std::string& path, const std::vector<std::string>& comments,
                     const std::vector<std::string>& columns) {
    csv_ = std::make_unique<io::CsvAppender>(path, comments, columns, io::CsvAppender::Mode::Create);
    n_columns_ = columns.size();
    rows_ = 0;
}

void HeldCsv::reopen(const std::string& path, const std::vector<std::string>& columns, std::uint64_t rows) {
    io::truncate_csv_rows(path, rows);
    csv_ = std::make_unique<io::CsvAppender>(path, std::vector<std::string>{}, columns,
                                             io::CsvAppender::Mode::Append);
    n_columns_ = columns.size();
    rows_ = rows;
}

void HeldCsv::hold(std::span<const double> row) {
    held_.insert(held_.end(), row.begin(), row.end());
    ++held_rows_;
}

void HeldCsv::commit() {
    if (!csv_ || held_rows_ == 0) return;
    for (std::size_t r = 0; r < held_rows_; ++r)
        csv_->row(std::span<const double>(held_.data() + r * n_columns_, n_columns_));
    csv_->flush();
    rows_ += held_rows_;
    held_.clear();
    held_rows_ = 0;
}

std::size_t HeldCsv::discard() {
    const std::size_t n = held_rows_;
    held_.clear();
    held_rows_ = 0;
    return n;
}

void HeldCsv::close() {
    commit();
    csv_.reset();
}

} // namespace ms::run
