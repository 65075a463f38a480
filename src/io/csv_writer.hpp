#pragma once
// CSV output. Time series are appended and flushed in whole lines with one
// write() per batch, so a kill -9 at any moment leaves a file of complete
// rows (the reader also drops a trailing partial line, and a resumed run
// truncates back to the checkpoint time).
#include <span>
#include <string>
#include <vector>

#include "common/csv_table.hpp"

#include "dem/particles.hpp"
#include "dem/world.hpp"

namespace ms::io {

/// One text field of a CSV row or header as RFC 4180 wants it (quoted, with
/// quotes doubled, when it holds ',', '"' or a line break), and never a
/// spreadsheet formula (a leading '=', '+', '-', '@', tab or CR gets a '\'').
/// Case names are restricted at parse time, so for them this changes nothing;
/// it guards whatever other text reaches a CSV.
std::string csv_field(const std::string& text);

class CsvAppender {
  public:
    enum class Mode { Create, Append };
    /// Create: new file with "# comment" lines and the column header.
    /// Append: the file must exist with the same column header; an incomplete
    /// last line (from a crash) is cut off first.
    CsvAppender(std::string path, const std::vector<std::string>& comments,
                const std::vector<std::string>& columns, Mode mode);
    ~CsvAppender();
    CsvAppender(const CsvAppender&) = delete;
    CsvAppender& operator=(const CsvAppender&) = delete;

    /// Buffer one row (values.size() must equal the column count).
    void row(std::span<const double> values);
    /// Write every buffered row with one write() call.
    void flush();
    const std::string& path() const { return path_; }
    std::size_t columns() const { return n_columns_; }

  private:
    std::string path_;
    std::size_t n_columns_ = 0;
    int fd_ = -1;
    std::string buffer_;
};

using ms::CsvTable;
/// How this program reads back a CSV it wrote (CsvAppender): an empty field is
/// an error, and a last line without '\n' (a run killed mid-write) is not a row.
inline constexpr CsvOptions kOwnCsv{.last_line_needs_newline = true, .empty_is_nan = false};
/// Read a CSV written by CsvAppender (kOwnCsv); errors name the file, line and column.
CsvTable read_csv(const std::string& path);
/// Cut a CSV after its first `rows` data rows (the comments and the header
/// before them are kept). Throws ms::Error when it has fewer complete rows.
void truncate_csv_rows(const std::string& path, std::uint64_t rows);
/// Keep the rows before the first whose first column exceeds t_max (resume). Returns rows kept.
std::size_t truncate_csv_after(const std::string& path, double t_max);

/// One file of particle states, in id order:
/// id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,fx_N,fy_N,fz_N,radius_m,material
void write_particles_csv(const std::string& path, const dem::Particles& p,
                         const dem::MaterialTable& materials, double time_s);

/// Wall-group time series: t_s, then per group fx_N, fy_N, fz_N, torque_axis_Nm.
/// Each row is the mean over the steps since the previous row.
/// Its columns and comment lines (run/groups_csv.hpp writes the rows).
std::vector<std::string> group_columns(const std::vector<dem::WallGroup>& groups);
std::vector<std::string> group_comments(const dem::EngineSettings& settings);

} // namespace ms::io
