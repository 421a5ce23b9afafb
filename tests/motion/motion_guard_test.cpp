// Degenerate motions and absurd arguments are refused before any work, with exit 2 and a message
// naming the file or the option (#23 items 5 and 9): a window of a few samples, a 2-sample record, a
// FIFO, a resampling step giving billions of samples, absurd spectrum periods, a PNG into a missing
// folder; and the Fourier amplitude by FFT equals the direct DFT it replaced to round-off.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/motion.hpp"
#include "io/paths.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

fs::path motions() { return io::shared_root() / "data" / "ground_motions"; }
fs::path out() {
  const fs::path p = fs::absolute("test_out/motion_guard");
  fs::create_directories(p);
  return p;
}

// The direct DFT that motion_stats used before the FFT (the reference).
std::vector<double> direct_dft_amplitude(const std::vector<double>& acc, double dt, size_t kmax) {
  const size_t n = acc.size();
  std::vector<double> amp(kmax + 1, 0.0);
  for (size_t k = 1; k <= kmax; ++k) {
    const double th = -2.0 * M_PI * double(k) / double(n);
    std::complex<double> sum = 0;
    const std::complex<double> w(std::cos(th), std::sin(th));
    for (size_t b = 0; b < n; b += 64) {
      std::complex<double> z(std::cos(th * double(b)), std::sin(th * double(b)));
      const size_t e = std::min(n, b + 64);
      for (size_t i = b; i < e; ++i) {
        sum += acc[i] * z;
        z *= w;
      }
    }
    amp[k] = std::abs(sum) * dt;
  }
  return amp;
}

}  // namespace

TEST_CASE("the Fourier amplitude by FFT equals the direct DFT on real records to round-off", "[motion][fft]") {
  for (const char* f : {"kobe_1995/NIS090.AT2", "eqsig_test_motion/test_motion_dt0p01.txt", "el_centro_1940/elCentro.AT2"}) {
    const auto rec = io::read_motion(motions() / f, "auto", std::string(f).find("eqsig") != std::string::npos ? "m/s2" : "auto");
    const size_t n = rec.acc.size();
    const double df = 1.0 / (double(n) * rec.dt);
    const size_t kmax = std::min(n / 2, size_t(std::min(50.0, 0.5 / rec.dt) / df));
    const auto fft = io::fourier_amplitude(rec.acc, rec.dt, kmax);
    const auto dft = direct_dft_amplitude(rec.acc, rec.dt, kmax);
    double peak = 0, err = 0;
    size_t kf = 1, kd = 1;
    for (size_t k = 1; k <= kmax; ++k) {
      peak = std::max(peak, dft[k]);
      err = std::max(err, std::fabs(fft[k] - dft[k]));
      if (fft[k] > fft[kf]) kf = k;
      if (dft[k] > dft[kd]) kd = k;
    }
    std::printf("FFT vs DFT %s: N = %zu, %zu bins, max |diff| / peak = %.3g (tolerance 1e-10), peak bin %zu vs %zu\n", f, n,
                kmax, err / peak, kf, kd);
    CHECK(err / peak < 1e-10);
    CHECK(kf == kd);
  }
}

TEST_CASE("degenerate motions and absurd arguments exit 2 before any output", "[motion][guards]") {
  const std::string kobe = (motions() / "kobe_1995" / "NIS090.AT2").string();
  const fs::path d = out();
  // a 2-sample CSV and a 20-sample one (processing would divide by a zero determinant)
  { std::ofstream(d / "two_samples.csv") << "# units = m/s2\ntime_s,accel_m_per_s2\n0,0.5\n0.01,-0.5\n"; }
  {
    std::ofstream f(d / "twenty_samples.csv");
    f << "# units = m/s2\ntime_s,accel_m_per_s2\n";
    for (int i = 0; i < 20; ++i) f << 0.01 * i << "," << std::sin(0.7 * i) << "\n";
  }
  const fs::path fifo = d / "fifo.AT2";
  fs::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  struct Case {
    std::string args, fragment;
  };
  const std::string o = (d / "processed.csv").string();
  const std::vector<Case> cases = {
      {"motion process '" + kobe + "' --window 0.01 -o '" + o + "'", "window_s: a 0.01 s window holds 2 samples"},
      {"motion process '" + kobe + "' --window 0.2 -o '" + o + "'", "expected a window of at least 32 samples"},
      {"motion process '" + (d / "two_samples.csv").string() + "' -o '" + o + "'", "a record of 2 samples"},
      {"motion process '" + (d / "twenty_samples.csv").string() + "' -o '" + o + "'", "a record of 20 samples"},
      {"motion process '" + kobe + "' --dt 1e-9 -o '" + o + "'", "--dt: 1e-09 s gives"},
      {"motion process '" + kobe + "' --dt nan -o '" + o + "'", "--dt"},
      {"motion process '" + kobe + "' --window-start nan -o '" + o + "'", "window_start_s"},
      {"motion process '" + kobe + "' --taper nan -o '" + o + "'", "taper_s"},
      {"motion info '" + fifo.string() + "'", "is not a regular file (a FIFO)"},
      {"motion process '" + fifo.string() + "' -o '" + o + "'", "is not a regular file (a FIFO)"},
      {"spectrum '" + fifo.string() + "' -o '" + o + "'", "is not a regular file (a FIFO)"},
      {"motion info /dev/zero", "is not a regular file (a device)"},
      {"motion info '" + d.string() + "'", "is a folder"},
      {"spectrum '" + kobe + "' --periods 1e-300 -o '" + o + "'", "--periods: period 1e-300 s; expected periods within [0.0001, 100] s"},
      {"spectrum '" + kobe + "' --periods 0.5,1e300 -o '" + o + "'", "period 1e+300 s"},
      {"spectrum '" + kobe + "' --periods 0.5 --png '" + (d / "no_such_folder" / "s.png").string() + "' -o '" + o + "'",
       "--png: the folder"},
  };
  int ok = 0;
  for (const auto& c : cases) {
    fs::remove(o);
    const auto r = test::run_ryudo(c.args);
    INFO(c.args << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find(c.fragment) != std::string::npos);
    if (c.args.find("nan") == std::string::npos) CHECK(r.output.find("nan") == std::string::npos);
    CHECK(r.output.find("Traceback") == std::string::npos);
    CHECK(!fs::exists(o));  // nothing written
    ok += r.rc == 2 && r.output.find(c.fragment) != std::string::npos && !fs::exists(o);
  }
  std::printf("degenerate motions and arguments: %zu tried, %d refused with exit 2 and the message, no output\n", cases.size(), ok);
  CHECK(ok == int(cases.size()));
}

TEST_CASE("motion info of a 228,000-sample record finishes (FFT, not a direct DFT)", "[motion][fft]") {
  // NIS090 repeated to 228,000 samples at its dt (the length of a long broadband record)
  const auto rec = io::read_motion(motions() / "kobe_1995" / "NIS090.AT2");
  std::vector<double> a;
  while (a.size() < 228000) a.insert(a.end(), rec.acc.begin(), rec.acc.end());
  a.resize(228000);
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = io::motion_stats(a, rec.dt);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("motion_stats of 228000 samples: %.3f s (f at max FAS %.4f Hz)\n", sec, s.f_peak_raw_hz);
  CHECK(s.f_peak_raw_hz > 0);
  CHECK(std::isfinite(s.f_peak_smooth_hz));
}
