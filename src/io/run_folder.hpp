#pragma once
// The run folder: one run per folder, never silently overwritten, with a log
// that goes to the folder and to stderr.
#include <cstdio>
#include <string>
#include <vector>

namespace ms::io {

/// Names in dir that show it holds a run (summary.json, signals.csv,
/// case.resolved.toml, groups.csv, checkpoint*). Empty if dir does not exist.
std::vector<std::string> run_markers_in(const std::string& dir);

/// Make dir ready for a new run. If it holds a run: without force throw
/// ms::Error and touch nothing; with force remove the previous run's outputs
/// (the marker files, log.txt, vtk/ and particles/), leaving other files alone.
void prepare_run_folder(const std::string& dir, bool force);

/// Log lines to DIR/log.txt (flushed per line) and to stderr. A line the file
/// does not take (write or flush fails) throws ms::Error naming the file and
/// the reason.
class RunLog {
  public:
    RunLog() = default;
    /// append: keep an existing log (resume).
    explicit RunLog(const std::string& path, bool append = false) { open(path, append); }
    /// (Re)open on a file; append: keep an existing log (resume). Throws ms::Error naming the file.
    void open(const std::string& path, bool append = false);
    ~RunLog();
    RunLog(const RunLog&) = delete;
    RunLog& operator=(const RunLog&) = delete;

    void info(const std::string& msg);
    void warn(const std::string& msg) { info("warning: " + msg); }
    /// To the file only (the progress line owns the terminal).
    void file_only(const std::string& msg);
    /// Called before writing to stderr, so an updating progress line can be cleared first.
    void set_stderr_guard(void (*clear)(void*), void* ctx) { clear_ = clear, clear_ctx_ = ctx; }

    /// A write to the file failed (the error was thrown once; stderr only since).
    bool failed() const { return failed_; }

  private:
    std::FILE* file_ = nullptr;
    std::string path_;
    bool failed_ = false;
    void (*clear_)(void*) = nullptr;
    void* clear_ctx_ = nullptr;
    void write_file(const std::string& line);
};

} // namespace ms::io
