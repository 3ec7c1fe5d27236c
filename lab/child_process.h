// SPDX-License-Identifier: Apache-2.0
// The child processes of a bus run: started in their own process group (a
// stop reaches the child and nothing else) and ended with mrm-lab, even when
// mrm-lab is killed outright; waited for with a timeout; stopped politely,
// then firmly.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace mrm::lab {

// Starts argv (argv[0]: the program's path) with stdout and stderr to log_path;
// -1 when the fork fails.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log_path);

// Waits up to timeout_s for pid; returns its status or -1 when still running.
int wait_for(pid_t pid, double timeout_s);

// SIGTERM, and after 3 s SIGKILL to its group; pid <= 0: nothing.
void stop(pid_t pid);

enum class Ready { kSaid, kExited, kTimeout };
// Waits until the process's log holds `line` (the process says it is ready),
// it exits, or `timeout_s` passes.
Ready wait_until_said(pid_t pid, const std::string& log, const char* line, double timeout_s);

// The last 5 lines of a log, each on its own indented line (for an error message).
std::string tail(const std::string& path);

// The whole file ("" when unreadable).
std::string read_text(const std::string& path);

}  // namespace mrm::lab
