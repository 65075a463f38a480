#pragma once
// A time series file whose rows are held back until the run commits them
// (after a passed health check): the file only ever holds rows of a state
// known to be sound, a failed run drops the rest, and a checkpoint records
// how many rows belong to it, so a resumed run cuts the file back to them.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"

namespace ms::run {

class HeldCsv {
  public:
    /// A new file with "# comment" lines and the header.
    void create(const std::string& path, const std::vector<std::string>& comments,
                const std::vector<std::string>& columns);
    /// Resume: cut the file back to its first `rows` data rows (rows written
    /// after the checkpoint, and a partial last line, go) and append.
    void reopen(const std::string& path, const std::vector<std::string>& columns, std::uint64_t rows);
    void hold(std::span<const double> row);
    /// Write the held rows with one write() (whole lines: a kill -9 leaves complete rows).
    void commit();
    /// Drop the held rows; returns how many.
    std::size_t discard();
    /// Commit and close.
    void close();
    /// Rows in the file (committed).
    std::uint64_t rows() const { return rows_; }
    bool is_open() const { return csv_ != nullptr; }

  private:
    std::unique_ptr<io::CsvAppender> csv_;
    std::size_t n_columns_ = 0;
    std::vector<double> held_; // rows not yet committed, flattened
    std::size_t held_rows_ = 0;
    std::uint64_t rows_ = 0;
};

} // namespace ms::run
