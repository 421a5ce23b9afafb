#include "core/log.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>

namespace ryudo::log {

namespace {
Level g_level = Level::info;
std::ofstream g_file;
std::mutex g_mutex;
double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
const char* tag(Level l) {
  switch (l) {
    case Level::debug: return "debug";
    case Level::info: return "info";
    case Level::warn: return "warning";
    case Level::error: return "error";
  }
  return "";
}
}  // namespace

void set_level(Level level) { g_level = level; }
Level level() { return g_level; }

void open_file(const std::filesystem::path& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_file.is_open()) g_file.close();
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  g_file.open(path, std::ios::app);
}

void close_file() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_file.is_open()) g_file.close();
}

void write(Level l, const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (l >= g_level) {
    if (l == Level::info)
      std::fprintf(stderr, "%s\n", message.c_str());
    else
      std::fprintf(stderr, "%s: %s\n", tag(l), message.c_str());
  }
  if (g_file.is_open()) g_file << "[" << tag(l) << "] " << message << '\n' << std::flush;
}

Progress::Progress(std::string stage, double t_end, double plain_interval_s)
    : stage_(std::move(stage)), t_end_(t_end), interval_(plain_interval_s), start_(now_s()),
      tty_(::isatty(2) != 0) {}

void Progress::update(double t, long steps) {
  const double now = now_s();
  const double min_gap = tty_ ? 0.2 : interval_;
  if (now - last_print_ < min_gap) return;
  last_print_ = now;
  const double el = now - start_;
  const double rate = el > 0 ? steps / el : 0.0;
  const double frac = t_end_ > 0 ? t / t_end_ : 0.0;
  const double eta = frac > 1e-9 ? el * (1.0 / frac - 1.0) : 0.0;
  std::string line = fmt::format("{}: t = {:.3f}/{:.3f} s  {:.0f} steps/s  ETA {:.0f} s", stage_, t,
                                 t_end_, rate, eta);
  std::lock_guard<std::mutex> lock(g_mutex);
  if (tty_)
    std::fprintf(stderr, "\r%s   ", line.c_str());
  else
    std::fprintf(stderr, "%s\n", line.c_str());
}

void Progress::finish(double t, long steps) {
  const double el = now_s() - start_;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  write(Level::info, fmt::format("{}: done, t = {:.4f} s, {} steps in {:.2f} s", stage_, t, steps, el));
}

}  // namespace ryudo::log
