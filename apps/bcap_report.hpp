// The b-CAP session's opening and closing lines of parallax_stream and parallax_robot.
// Not part of the library: a helper of the example programs.
#pragma once

#include <cstdio>
#include <parallax/io/bcap_session.hpp>
#include <string>

#include "cli.hpp"

namespace bcap_report {

/// Opens the session; on failure prints the step and what went wrong, and returns false.
inline bool open(const char* program, parallax::io::bcap::Session& s, const std::string& host,
                 int port) {
  if (s.open({})) return true;
  char text[128];
  std::fprintf(stderr, "%s: b-CAP session to %s:%d failed at %s: %s\n", program, host.c_str(), port,
               parallax::io::bcap::to_string(s.report().failed_step),
               parallax::io::bcap::describe(s.report().failed, text, sizeof text));
  return false;
}

/// Closes the session (the orderly shutdown, unless a failure already did it), prints the
/// stream's summary and any failure, and returns the exit code: 1 after a failure or a failed
/// shutdown request, 130/143 after a signal, else 0.
inline int close(const char* program, parallax::io::bcap::Session& s, long accepted) {
  if (cli::stop_requested()) std::printf("%s: stopped by signal: orderly shutdown\n", program);
  s.close();
  const parallax::io::bcap::SessionReport& r = s.report();
  std::printf(
      "%s: b-CAP %ld points accepted, %ld E_BUF_FULL answered with the same point, %ld busy; %d "
      "shutdown requests failed\n",
      program, accepted, r.buf_full, r.busy, r.shutdown_failures);
  if (r.failed_step != parallax::io::bcap::Step::none) {
    char text[128];
    std::fprintf(stderr, "%s: the stream stopped at %s: %s; slave mode left, session closed\n",
                 program, parallax::io::bcap::to_string(r.failed_step),
                 parallax::io::bcap::describe(r.failed, text, sizeof text));
    return cli::exit_code(1);
  }
  return cli::exit_code(r.shutdown_failures == 0 ? 0 : 1);
}

}  // namespace bcap_report
