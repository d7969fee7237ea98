#pragma once

// The launcher's process supervisor: starts the processes of a launch file (fork/exec, each
// child's stdout and stderr through a pipe, prefixed with its name), watches them (poll over
// the pipes and a signalfd for SIGINT/SIGTERM/SIGCHLD), stops them (SIGTERM in reverse start
// order, SIGKILL after stop_timeout_s) and reports how each one ended.

#include <string>

#include "services/cli/launch_file.hpp"

namespace shipauto::cli {

// Runs the processes of `launch` until every one has ended, SIGINT/SIGTERM arrives, or
// `duration_s` has passed (0: no limit), and returns the exit code: kExitOk if every
// required process ended with exit code 0, kExitRuntimeFailure otherwise (non-zero exit,
// killed by a signal, could not be executed) or when the launcher itself cannot run.
// Every child runs in the launch file's directory, in the launcher's process group, with
// the launcher's environment. SIGINT, SIGTERM and SIGCHLD are blocked in the calling thread
// while it runs (the previous mask is restored afterwards). Throws on an unexpected failure
// after having stopped (SIGKILL) and reaped every child.
[[nodiscard]] int supervise(const LaunchFile& launch, double duration_s);

// "SIGKILL", or "signal 42".
std::string signal_text(int sig);

// An argument as a shell would need it (for the start-up line): unchanged when plain,
// otherwise in single quotes.
std::string shell_quote(const std::string& arg);

}  // namespace shipauto::cli
