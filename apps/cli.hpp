// The examples' one option parser ("tool manners"): every program declares its
// options once, with their meaning, default and accepted range, and gets from that table
//   --help / -h      usage with each option's meaning and default, on stdout, exit 0;
//   --version        "<program> (parallax X.Y.Z)" on stdout, exit 0;
//   unknown option   "unknown option --x", exit 2;
//   bad value        "--port 0: must be an integer in [1, 65535]", exit 2;
//   stray argument   "unexpected argument x", exit 2 (unless the program takes positionals);
// plus line-buffered stdout (progress lines show through `| tee log` as they are printed) and
// SIGINT/SIGTERM capture for the long-running tools (`install_stop_signals`, then
// `stop_requested()` in the loop and `exit_code(normal)` at the end: 130 / 143 when stopped).
// Not part of the library: a helper of the example programs.
#pragma once

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <vector>

#include "parallax/version.hpp"

namespace cli {

/// A closed or open interval written as in the help text, e.g. "(0, 3600]" or "[1, 65535]".
struct Range {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
  bool lo_open = false, hi_open = false;
  std::string text;

  static Range parse(const std::string& s) {
    Range r;
    r.text = s;
    const auto comma = s.find(',');
    if (s.size() < 5 || comma == std::string::npos || (s.front() != '[' && s.front() != '(') ||
        (s.back() != ']' && s.back() != ')')) {
      std::fprintf(stderr, "cli: bad range literal %s\n", s.c_str());
      std::abort();  // a programming error in the example, not a user error
    }
    r.lo_open = s.front() == '(';
    r.hi_open = s.back() == ')';
    const std::string lo = s.substr(1, comma - 1), hi = s.substr(comma + 1, s.size() - comma - 2);
    r.lo = lo.find("inf") != std::string::npos ? -HUGE_VAL : std::strtod(lo.c_str(), nullptr);
    r.hi = hi.find("inf") != std::string::npos ? HUGE_VAL : std::strtod(hi.c_str(), nullptr);
    return r;
  }
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

class Parser {
 public:
  /// `usage` is the synopsis after the program name; `summary` one paragraph of what it does.
  Parser(std::string program, std::string usage, std::string summary)
      : program_(std::move(program)), usage_(std::move(usage)), summary_(std::move(summary)) {}

  /// A switch without a value.
  void flag(const std::string& name, bool* out, const std::string& help) {
    add(
        name, "", help, "off",
        [out](const char*) {
          *out = true;
          return std::string();
        },
        false);
  }

  /// A real number in `range` ("(0, 3600]"), in `unit` (shown in help and errors).
  void number(const std::string& name, double* out, const std::string& range,
              const std::string& unit, const std::string& help) {
    const Range r = Range::parse(range);
    add(name, "X", help + (unit.empty() ? "" : " [" + unit + "]") + ", in " + r.text, format(*out),
        [out, r, unit](const char* v) {
          char* end = nullptr;
          const double d = std::strtod(v, &end);
          if (end == v || *end != '\0' || !r.contains(d))
            return std::string("must be a number in ") + r.text + (unit.empty() ? "" : " " + unit);
          *out = d;
          return std::string();
        });
  }

  /// A whole number in `range`.
  template <class Int>
  void integer(const std::string& name, Int* out, const std::string& range,
               const std::string& help) {
    const Range r = Range::parse(range);
    add(name, "N", help + ", in " + r.text, std::to_string(*out), [out, r](const char* v) {
      char* end = nullptr;
      const long long n = std::strtoll(v, &end, 10);
      if (end == v || *end != '\0' || !r.contains(static_cast<double>(n)))
        return std::string("must be an integer in ") + r.text;
      *out = static_cast<Int>(n);
      return std::string();
    });
  }

  /// Free text (a host name, a file).
  void text(const std::string& name, std::string* out, const std::string& metavar,
            const std::string& help) {
    add(name, metavar, help, out->empty() ? "none" : *out, [out](const char* v) {
      if (*v == '\0') return std::string("must not be empty");
      *out = v;
      return std::string();
    });
  }

  /// One of `choices`.
  void choice(const std::string& name, std::string* out, const std::vector<std::string>& choices,
              const std::string& help) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
    add(name, list, help, out->empty() ? "none" : *out, [out, choices, list](const char* v) {
      for (const auto& c : choices)
        if (c == v) {
          *out = v;
          return std::string();
        }
      return "must be one of " + list;
    });
  }

  /// Accept positional arguments (collected in order) instead of refusing them; the usage
  /// string given to the constructor names them.
  void positionals(std::vector<std::string>* out) { positionals_ = out; }

  /// Parses argv. Returns -1 to go on, or the exit code to return now (0 after --help, 2 on a
  /// usage error, whose message is on stderr). Makes stdout line-buffered.
  int parse(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        print_help(stdout);
        return 0;
      }
      if (a == "--version") {
        std::printf("%s (parallax %s)\n", program_.c_str(), PARALLAX_VERSION_STRING);
        return 0;
      }
      if (a.size() > 1 && a[0] == '-') {
        const Option* o = find(a);
        if (!o) return fail("unknown option " + a);
        given_.push_back(a);
        if (!o->takes_value) {
          o->apply(nullptr);
          continue;
        }
        if (i + 1 >= argc) return fail(a + " needs a value (" + o->metavar + ")");
        const char* v = argv[++i];
        const std::string err = o->apply(v);
        if (!err.empty()) return fail(a + " " + v + ": " + err);
        continue;
      }
      if (!positionals_) return fail("unexpected argument " + a);
      positionals_->push_back(a);
    }
    return -1;
  }

  /// Whether option `name` was on the command line (after `parse`).
  bool given(const std::string& name) const {
    for (const auto& g : given_)
      if (g == name) return true;
    return false;
  }

  void print_help(std::FILE* f) const {
    std::fprintf(f, "usage: %s %s\n\n%s\n\noptions:\n", program_.c_str(), usage_.c_str(),
                 summary_.c_str());
    for (const auto& o : options_) {
      const std::string lhs = o.name + (o.takes_value ? " " + o.metavar : "");
      std::fprintf(f, "  %-28s %s (default: %s)\n", lhs.c_str(), o.help.c_str(),
                   o.default_text.c_str());
    }
    std::fprintf(f, "  %-28s %s\n", "-h, --help", "this text, then exit 0");
    std::fprintf(f, "  %-28s %s\n", "--version",
                 "the program's and the library's version, then exit 0");
  }

 private:
  struct Option {
    std::string name, metavar, help, default_text;
    std::function<std::string(const char*)> apply;
    bool takes_value;
  };

  void add(const std::string& name, const std::string& metavar, const std::string& help,
           const std::string& default_text, std::function<std::string(const char*)> apply,
           bool takes_value = true) {
    options_.push_back({name, metavar, help, default_text, std::move(apply), takes_value});
  }
  const Option* find(const std::string& name) const {
    for (const auto& o : options_)
      if (o.name == name) return &o;
    return nullptr;
  }
  int fail(const std::string& what) const {
    std::fprintf(stderr, "%s: %s\n", program_.c_str(), what.c_str());
    std::fprintf(stderr, "usage: %s %s (--help for more)\n", program_.c_str(), usage_.c_str());
    return 2;
  }
  static std::string format(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  std::string program_, usage_, summary_;
  std::vector<Option> options_;
  std::vector<std::string> given_;
  std::vector<std::string>* positionals_ = nullptr;
};

/// Creates `dir` and its missing parents; false (with a message naming it) if it cannot.
inline bool make_dirs(const std::string& program, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create %s: %s\n", program.c_str(), dir.c_str(),
                 ec.message().c_str());
    return false;
  }
  return true;
}

namespace detail {
inline volatile std::sig_atomic_t g_stop_signal = 0;
inline void on_stop_signal(int sig) { g_stop_signal = sig; }
}  // namespace detail

/// SIGINT and SIGTERM set a flag instead of killing the process (no SA_RESTART: a blocking
/// poll returns early), so a tool can print its summary and leave through `exit_code`.
inline void install_stop_signals() {
  struct sigaction sa = {};
  sa.sa_handler = detail::on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
inline bool stop_requested() { return detail::g_stop_signal != 0; }
/// 128 + the signal that stopped the run (130 SIGINT, 143 SIGTERM), else `normal`.
inline int exit_code(int normal) {
  return detail::g_stop_signal != 0 ? 128 + static_cast<int>(detail::g_stop_signal) : normal;
}

}  // namespace cli
