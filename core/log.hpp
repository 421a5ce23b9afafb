#pragma once
// Logging with levels to the console (stderr) and, once opened, to a run.log file.
#include <fmt/format.h>

#include <filesystem>
#include <string>

namespace ryudo::log {

enum class Level { debug = 0, info = 1, warn = 2, error = 3 };

void set_level(Level level);
Level level();
// Mirrors every message into `path` (appending) until close_file().
void open_file(const std::filesystem::path& path);
void close_file();
void write(Level level, const std::string& message);

template <class... A>
void info(fmt::format_string<A...> f, A&&... a) { write(Level::info, fmt::format(f, std::forward<A>(a)...)); }
template <class... A>
void warn(fmt::format_string<A...> f, A&&... a) { write(Level::warn, fmt::format(f, std::forward<A>(a)...)); }
template <class... A>
void error(fmt::format_string<A...> f, A&&... a) { write(Level::error, fmt::format(f, std::forward<A>(a)...)); }
template <class... A>
void debug(fmt::format_string<A...> f, A&&... a) {
  if (level() <= Level::debug) write(Level::debug, fmt::format(f, std::forward<A>(a)...));
}

// A progress line: redrawn in place on a TTY, a plain line every `plain_interval_s` otherwise.
class Progress {
 public:
  Progress(std::string stage, double t_end, double plain_interval_s = 10.0);
  void update(double t, long steps);
  void finish(double t, long steps);

 private:
  std::string stage_;
  double t_end_, interval_, start_, last_print_ = -1e300;
  bool tty_;
};

}  // namespace ryudo::log
