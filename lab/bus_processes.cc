// SPDX-License-Identifier: Apache-2.0
#include "lab/bus_processes.h"

#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

#include "lab/child_process.h"

namespace mrm::lab {

namespace {

// argv of mrm-sim and mrm-master: both read the same bench on the same buses.
std::vector<std::string> with_bench(const BusRunSpec& spec, const BusRunFiles& files,
                                    std::vector<std::string> head,
                                    const std::vector<std::string>& tail) {
  for (const std::string& a : {std::string("--can"), files.all_ifaces, std::string("--config"),
                               spec.config_path, std::string("--situation"), spec.situation})
    head.push_back(a);
  head.insert(head.end(), tail.begin(), tail.end());
  if (spec.duration_s > 0) {
    head.push_back("--duration");
    head.push_back(std::to_string(spec.duration_s));
  }
  return head;
}

}  // namespace

void BusProcesses::stop_all() {
  stop(sim);
  stop(master);
  for (pid_t p : joints) stop(p);
  for (pid_t p : recorders) stop(p);
}

bool start_recorders(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                     std::string* error) {
  for (size_t b = 0; files.record && b < spec.ifaces.size(); ++b) {
    const std::string rlog = files.record_log(b);
    const pid_t recorder = spawn({spec.bin_dir + "/mrm-trace", "record", "--can", spec.ifaces[b],
                                  "--out", files.bus_logs[b]},
                                 rlog);
    if (recorder < 0) {
      p->stop_all();
      *error = std::string("cannot start mrm-trace record: fork: ") + std::strerror(errno);
      return false;
    }
    p->recorders.push_back(recorder);
    // "mrm-trace record: recording IFACE to FILE" once its socket is bound:
    // the recording starts before the first frame of the run.
    if (wait_until_said(recorder, rlog, ": recording ", 10.0) == Ready::kExited) {
      p->recorders.pop_back();
      p->stop_all();
      *error = "mrm-trace record exited at once:" + tail(rlog);
      return false;
    }
  }
  return true;
}

bool start_modules(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                   std::string* error) {
  const std::string& work = files.work;
  std::vector<std::string> args = with_bench(
      spec, files, {spec.bin_dir + "/mrm-sim", "--modules-only"},
      {"--controller", spec.controller, "--out", work, "--quiet", "--stats", work + "/sim.json",
       // Its first SYNC comes after every joint is up (up to 120 s, below) and
       // the master has booted them (its node and start timeouts): mrm-sim's
       // default 30 s ran out while 12 joints started in a loaded UML.
       "--wait-first-sync", "300"});
  if (spec.seed) {
    args.push_back("--seed");
    args.push_back(std::to_string(spec.seed));
  }
  args.insert(args.end(), spec.sim_extra.begin(), spec.sim_extra.end());
  p->sim = spawn(args, work + "/sim.log");
  if (p->sim < 0) {
    p->sim = -1;
    p->stop_all();
    *error = std::string("cannot start mrm-sim: fork: ") + std::strerror(errno);
    return false;
  }
  // "mrm-sim: modules ready on IFACE": its socket is open.
  if (wait_until_said(p->sim, work + "/sim.log", "modules ready", 10.0) != Ready::kSaid) {
    p->stop_all();
    *error = "mrm-sim did not get ready:" + tail(work + "/sim.log");
    return false;
  }
  return true;
}

bool start_joints(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                  std::string* error) {
  for (int i = 1; i <= spec.joints; ++i) {
    std::vector<std::string> args = {
        spec.bin_dir + "/mrm-joint",
        "--joint",
        std::to_string(i),
        "--can",
        spec.ifaces[spec.joint_bus.empty() ? 0 : static_cast<size_t>(spec.joint_bus[i - 1])],
        "--config",
        spec.config_path,
        "--situation",
        spec.situation,
        "--controller",
        spec.controller,
        "--log",
        files.joint_telemetry(i),
        "--stats",
        files.work + "/joint" + std::to_string(i) + ".json"};
    if (spec.key_record) {
      const std::string keys = files.work + "/joint" + std::to_string(i) + ".keys";
      if (!arm::write_joint_key_file(keys, *spec.key_record, i, error)) {
        p->stop_all();
        return false;
      }
      args.insert(args.end(), {"--key-file", keys});
    }
    p->joints.push_back(spawn(args, files.joint_log(i)));
  }
  for (pid_t j : p->joints) {
    if (j < 0) {
      p->stop_all();
      *error = std::string("cannot start mrm-joint: fork: ") + std::strerror(errno);
      return false;
    }
  }
  // Every joint up ("mrm-joint N: up on IFACE": socket bound, boot-up
  // heartbeat sent) before the master, whose boot timeout (10 s) guards a
  // missing node, not the joints' start-up: inside a loaded UML the 12th of
  // 12 joint processes came up 13 s after the first.
  for (size_t j = 0; j < p->joints.size(); ++j) {
    const std::string log = files.joint_log(static_cast<int>(j + 1));
    const Ready r = wait_until_said(p->joints[j], log, ": up on ", 120.0);
    if (r != Ready::kSaid) {
      p->stop_all();
      *error =
          "mrm-joint " + std::to_string(j + 1) +
          (r == Ready::kTimeout ? " did not come up in 120 s:" : " exited before it came up:") +
          tail(log);
      return false;
    }
  }
  return true;
}

bool start_master(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                  std::string* error) {
  p->master = spawn(with_bench(spec, files, {spec.bin_dir + "/mrm-master", "run", "--lockstep"},
                               {"--stats", files.work + "/master.json"}),
                    files.work + "/master.log");
  if (p->master < 0) {
    p->master = -1;
    p->stop_all();
    *error = std::string("cannot start mrm-master: fork: ") + std::strerror(errno);
    return false;
  }
  return true;
}

bool wait_for_run(const BusRunSpec& spec, const BusRunFiles& files, BusProcesses* p,
                  int* sim_status, std::vector<std::string>* warnings, std::string* error) {
  const std::string& work = files.work;
  int status = -1;
  while ((status = wait_for(p->sim, 0.2)) == -1) {
    bool died = false;
    for (pid_t j : p->joints) {
      int st = 0;
      if (waitpid(j, &st, WNOHANG) == j) died = true;
    }
    int mst = 0;
    bool master_died = p->master > 0 && waitpid(p->master, &mst, WNOHANG) == p->master;
    if (master_died) {
      p->master = -1;
      // A master that ran its cycles and ended (status 0) is done, not dead:
      // on a loaded host it may end before mrm-sim has written its files.
      // mrm-sim is told (SIGUSR1): when the master's last SYNC or a last
      // COMMAND was lost on the bus it waits for a frame that never comes,
      // and ends now with what came instead of --wait-master later.
      if (WIFEXITED(mst) && WEXITSTATUS(mst) == 0) {
        master_died = false;
        kill(p->sim, SIGUSR1);
      }
    }
    if ((spec.interrupted && spec.interrupted->load()) || died || master_died) {
      p->stop_all();
      *error = master_died ? "mrm-master exited early:" + tail(work + "/master.log")
               : died      ? "a joint process exited early:" + tail(work + "/joint1.log") +
                            tail(work + "/joint2.log")
                      : "interrupted";
      return false;
    }
  }
  p->sim = -1;  // waited for: its pid is no longer ours to signal
  *sim_status = status;
  // The master ends after the same number of cycles and sends every joint
  // to pre-operational; then the joints are stopped.
  if (p->master > 0 && wait_for(p->master, 10.0) == -1) {
    warnings->push_back("mrm-master did not end after the run's cycles");
  }
  p->stop_all();
  return true;
}

}  // namespace mrm::lab
