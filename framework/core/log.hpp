// The engine's log, through spdlog: one logger ("cfsim") with a terminal sink and, during a run, a
// cfsim.log in the output folder. On the terminal, info lines (the probes' lines) go to stdout as
// they are, so that a shell log keeps them; warnings, errors and debug lines go to stderr prefixed
// "cfsim: <level>: ". The progress line is not a log message: it is written to the terminal only.
#pragma once

#include <exception>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace cf {

spdlog::logger& logger();

// The terminal's level (spdlog names: trace, debug, info, warning, error, off). The log file
// records info and above whatever the terminal shows, more when the level is more verbose.
void set_log_level(spdlog::level::level_enum level);
// "trace" ... "off"; throws std::invalid_argument naming the valid levels.
spdlog::level::level_enum parse_log_level(const std::string& name);

// While alive, the log is also written to `path`: a new file, or appended to (a resumed run).
class LogFile {
 public:
  enum class Mode { truncate, append };
  explicit LogFile(const std::string& path, Mode mode = Mode::truncate);
  ~LogFile();
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;

  // Runs f; an exception it throws is recorded in this file (the command's own report of it goes
  // to the terminal) and rethrown.
  template <class F>
  auto recording_errors(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const std::exception& e) {
      record_error(e.what());
      throw;
    }
  }

 private:
  void record_error(const std::string& message);
  spdlog::sink_ptr sink_;
};

// The terminal's progress line is on stderr and ends without a newline; a log line written while it
// shows erases it first. The runner tells the log whether one is showing.
void set_progress_line_showing(bool showing);
bool progress_line_showing();

}  // namespace cf
