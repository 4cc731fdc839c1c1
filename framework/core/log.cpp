#include "core/log.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/basic_file_sink.h>

namespace cf {
namespace {

// Only the run loop writes the progress line and logs, on the main thread; atomic all the same.
std::atomic<bool> progress_showing{false};
spdlog::level::level_enum terminal_level = spdlog::level::info;

class TerminalSink final : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    const std::string_view text(msg.payload.data(), msg.payload.size());
    if (progress_showing && isatty(STDERR_FILENO)) std::fputs("\r\033[K", stderr), progress_showing = false;
    if (msg.level == spdlog::level::info) {
      std::fwrite(text.data(), 1, text.size(), stdout);
      std::fputc('\n', stdout);
      std::fflush(stdout);
      return;
    }
    const auto level = spdlog::level::to_string_view(msg.level);
    std::fflush(stdout);
    std::fprintf(stderr, "cfsim: %.*s: %.*s\n", static_cast<int>(level.size()), level.data(), static_cast<int>(text.size()), text.data());
  }
  void flush_() override {
    std::fflush(stdout);
    std::fflush(stderr);
  }
};

std::shared_ptr<spdlog::logger> make_logger() {
  auto terminal = std::make_shared<TerminalSink>();
  terminal->set_level(terminal_level);
  auto l = std::make_shared<spdlog::logger>("cfsim", terminal);
  l->set_level(spdlog::level::trace);  // the sinks filter
  l->flush_on(spdlog::level::info);  // a killed run keeps every line it logged
  return l;
}

spdlog::level::level_enum file_level() { return std::min(terminal_level, spdlog::level::info); }

}  // namespace

spdlog::logger& logger() {
  static std::shared_ptr<spdlog::logger> l = make_logger();
  return *l;
}

void set_log_level(spdlog::level::level_enum level) {
  terminal_level = level;
  auto& sinks = logger().sinks();
  sinks.front()->set_level(level);
  for (std::size_t k = 1; k < sinks.size(); ++k) sinks[k]->set_level(file_level());
}

spdlog::level::level_enum parse_log_level(const std::string& name) {
  const auto level = spdlog::level::from_str(name);
  // from_str maps any unknown name to off; only "off" itself means it.
  if (level == spdlog::level::off && name != "off")
    throw std::invalid_argument(fmt::format("unknown log level '{}': one of trace, debug, info, warning, error, off", name));
  return level;
}

LogFile::LogFile(const std::string& path, Mode mode)
    : sink_(std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, mode == Mode::truncate)) {
  sink_->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%l] %v");
  sink_->set_level(file_level());
  logger().sinks().push_back(sink_);
}

LogFile::~LogFile() {
  sink_->flush();
  auto& sinks = logger().sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
}

void LogFile::record_error(const std::string& message) {
  sink_->log(spdlog::details::log_msg("cfsim", spdlog::level::err, message));
  sink_->flush();
}

void set_progress_line_showing(bool showing) { progress_showing = showing; }

bool progress_line_showing() { return progress_showing; }

}  // namespace cf
