// SPDX-License-Identifier: Apache-2.0
#include "lab/child_process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace mrm::lab {

pid_t spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid > 0) {
    setpgid(pid, pid);  // also here: no race with a stop right after the fork
    return pid;
  }
  // Child: its own process group so a stop reaches it and nothing else; and it
  // dies with mrm-lab, even when mrm-lab is killed outright.
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(1);
  FILE* log = std::fopen(log_path.c_str(), "w");
  if (log) {
    dup2(fileno(log), STDERR_FILENO);
    dup2(fileno(log), STDOUT_FILENO);
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
  _exit(127);
}

int wait_for(pid_t pid, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0) return 255 << 8;  // not our child any more: report a failure, not success
    if (std::chrono::steady_clock::now() >= until) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void stop(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  if (wait_for(pid, 3.0) == -1) {
    kill(-pid, SIGKILL);
    kill(pid, SIGKILL);
    wait_for(pid, 3.0);
  }
}

std::string tail(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  std::string out;
  for (size_t i = lines.size() > 5 ? lines.size() - 5 : 0; i < lines.size(); ++i)
    out += "\n    " + lines[i];
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Ready wait_until_said(pid_t pid, const std::string& log, const char* line, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (read_text(log).find(line) == std::string::npos) {
    int st = 0;
    if (waitpid(pid, &st, WNOHANG) != 0) return Ready::kExited;  // ended, or not our child
    if (std::chrono::steady_clock::now() > until) return Ready::kTimeout;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return Ready::kSaid;
}

}  // namespace mrm::lab
