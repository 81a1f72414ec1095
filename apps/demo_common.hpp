// Part of parallax_demo: what both of its modes (demo.cpp, demo_from_pixels.cpp)
// use: the per-case statistics they print and the pool that runs their runs on threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace parallax::demo {

inline std::string num(double v, int digits = 3) {
  if (std::isnan(v)) return "nan";
  if (!std::isfinite(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

/// Median, min and max of `v` (inf counts as the largest value: a run that never converged).
struct Stats {
  double median = NAN, min = NAN, max = NAN;
  int finite = 0, n = 0;
};
inline Stats stats(std::vector<double> v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  s.median =
      n % 2 ? v[n / 2] : (std::isfinite(v[n / 2]) ? 0.5 * (v[n / 2 - 1] + v[n / 2]) : v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  for (double x : v) s.finite += std::isfinite(x) ? 1 : 0;
  return s;
}

/// "median [min, max]", with "never" for inf.
inline std::string cell(const Stats& s, int digits) {
  auto f = [&](double x) { return std::isfinite(x) ? num(x, digits) : std::string("never"); };
  if (s.n == 1) return f(s.median);
  return f(s.median) + " [" + f(s.min) + ", " + f(s.max) + "]";
}

/// Calls `run(k)` for k in [0, count) on `jobs` threads (0: one per hardware thread), each k
/// once, in no set order. `run` must not throw. With a `label`, a progress line with an ETA
/// goes to stderr every 2 s or so ("label: 12/60 runs, 14 s, ETA 56 s").
template <class F>
void run_parallel(std::size_t count, int jobs, F run, const char* label = nullptr) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  const auto start = std::chrono::steady_clock::now();
  double last = 0;
  auto worker = [&]() {
    for (std::size_t k = next++; k < count; k = next++) {
      run(k);
      const std::size_t d = ++done;
      if (!label) continue;
      std::lock_guard<std::mutex> g(print);
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (el - last < 2 && d < count) continue;
      last = el;
      std::fprintf(stderr, "%s: %zu/%zu runs, %.0f s, ETA %.0f s\n", label, d, count, el,
                   el * static_cast<double>(count - d) / static_cast<double>(d));
    }
  };
  int n = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  n = std::min<int>(n, static_cast<int>(count));
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

}  // namespace parallax::demo
