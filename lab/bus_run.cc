#include "lab/bus_run.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "bench_config/bench_loader.h"
#include "sim_bus/lockstep_runner.h"

namespace mrm::lab {

namespace {

namespace fs = std::filesystem;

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

// Waits up to timeout_s for pid; returns its status or -1 when still running.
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

// Replaces the x3 columns of the simulator's CSV with each joint's own ESO
// estimate (the simulator cannot know it), matched by cycle.
bool merge_x3(const std::string& sim_csv, const std::vector<std::string>& joint_logs,
              const std::string& out_csv, std::vector<std::string>* warnings, std::string* error) {
  std::vector<uint64_t> missing(joint_logs.size(), 0);
  std::vector<std::map<uint64_t, std::string>> x3(joint_logs.size());
  for (size_t j = 0; j < joint_logs.size(); ++j) {
    std::ifstream f(joint_logs[j]);
    if (!f) {
      *error = "missing joint telemetry " + joint_logs[j];
      return false;
    }
    std::string line;
    std::getline(f, line);  // header: cycle,t,q_meas,tau_f_meas,tau_cmd,x1,x2,x3,...
    while (std::getline(f, line)) {
      std::vector<std::string> cols;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
      if (cols.size() < 8) continue;
      x3[j][std::stoull(cols[0])] = cols[7];
    }
  }
  std::ifstream in(sim_csv);
  std::ofstream out(out_csv + ".tmp");
  if (!in || !out) {
    *error = "cannot merge " + sim_csv;
    return false;
  }
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  uint64_t cycle = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
    for (size_t j = 0; j < joint_logs.size(); ++j) {
      const size_t col =
          1 + 8 * j + 6;  // t, then q,q_des,qdot,qdot_des,tau,tau_f,x3,dist per joint
      auto it = x3[j].find(cycle);
      if (it == x3[j].end()) ++missing[j];
      if (col < cols.size() && it != x3[j].end()) {
        // The joint logs %.17g (exact); print the shortest round trip like CsvWriter.
        char buf[64];
        char* end = std::to_chars(buf, buf + sizeof buf, std::stod(it->second)).ptr;
        cols[col].assign(buf, end);
      }
    }
    for (size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << cols[c];
    out << "\n";
    ++cycle;
  }
  out.close();
  for (size_t j = 0; j < missing.size(); ++j) {
    if (missing[j]) {
      warnings->push_back("joint " + std::to_string(j + 1) + ": telemetry has no x3 for " +
                          std::to_string(missing[j]) + " cycles (samples dropped?)");
    }
  }
  if (!out.good() || std::rename((out_csv + ".tmp").c_str(), out_csv.c_str()) != 0) {
    *error = "cannot write " + out_csv;
    return false;
  }
  return true;
}

// The first line where two files differ (1-based; 0: identical; -1: unreadable).
long first_difference(const std::string& a, const std::string& b) {
  std::ifstream fa(a), fb(b);
  if (!fa || !fb) return -1;
  std::string la, lb;
  for (long n = 1;; ++n) {
    const bool ga = static_cast<bool>(std::getline(fa, la));
    const bool gb = static_cast<bool>(std::getline(fb, lb));
    if (!ga && !gb) return 0;
    if (ga != gb || la != lb) return n;
  }
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

enum class Ready { kSaid, kExited, kTimeout };
// Waits until the process's log holds `line` (the process says it is ready),
// it exits, or `timeout_s` passes.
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

// Every nonzero count of a process's stats that a clean lock-step run never
// has, into *anomalies and one warning each.
void take_anomalies(const std::string& who, const nlohmann::json& stats,
                    const std::vector<std::string>& keys,
                    std::map<std::string, uint64_t>* anomalies,
                    std::vector<std::string>* warnings) {
  for (const std::string& k : keys) {
    const uint64_t v =
        stats.contains(k) && stats[k].is_number_unsigned() ? stats[k].get<uint64_t>() : 0;
    (*anomalies)[k] = v;
    if (!stats.contains(k)) warnings->push_back(who + ": its stats have no " + k);
    if (v) warnings->push_back(who + ": " + k + " = " + std::to_string(v));
  }
}

}  // namespace

bool run_on_bus_unguarded(const BusRunSpec& spec, sim::RunResult* result, std::string* error);

bool run_on_bus(const BusRunSpec& spec, sim::RunResult* result, std::string* error) {
  // Malformed telemetry or metrics from a child must end in a message, not a crash.
  try {
    return run_on_bus_unguarded(spec, result, error);
  } catch (const std::exception& e) {
    *error = std::string("unreadable output of the bus run: ") + e.what();
    return false;
  }
}

bool run_on_bus_unguarded(const BusRunSpec& spec, sim::RunResult* result, std::string* error) {
  if (spec.ifaces.empty() ||
      (!spec.joint_bus.empty() && spec.joint_bus.size() != static_cast<size_t>(spec.joints))) {
    *error = "no interface for every joint";
    return false;
  }
  for (int b : spec.joint_bus) {
    if (b < 0 || static_cast<size_t>(b) >= spec.ifaces.size()) {
      *error = "a joint on a bus with no interface";
      return false;
    }
  }
  const std::string tag = spec.situation + "_" + spec.controller;
  const std::string work = spec.out_dir + "/.bus_" + tag;
  std::error_code ec;
  fs::remove_all(work, ec);
  fs::create_directories(work, ec);
  std::vector<pid_t> joints;
  std::vector<std::string> logs;
  // The whole bus, recorded (candump format) so that `mrm-trace resim` can
  // replay each joint when a run differs; MRM_LAB_CANDUMP=0 turns it off.
  const char* want_dump = std::getenv("MRM_LAB_CANDUMP");
  const bool record = !(want_dump && std::string(want_dump) == "0");
  // One recording per bus: bus.log (the first), bus2.log, ...
  std::string all_ifaces;
  for (const std::string& i : spec.ifaces) all_ifaces += (all_ifaces.empty() ? "" : ",") + i;
  std::vector<std::string> bus_logs;
  for (size_t b = 0; b < spec.ifaces.size(); ++b)
    bus_logs.push_back(work + (b == 0 ? "/bus.log" : "/bus" + std::to_string(b + 1) + ".log"));
  const std::string bus_log = bus_logs.empty() ? work + "/bus.log" : bus_logs[0];
  std::vector<pid_t> recorders;
  pid_t master = -1;
  auto cleanup = [&] {
    stop(master);
    for (pid_t p : joints) stop(p);
    for (pid_t p : recorders) stop(p);
  };
  for (size_t b = 0; record && b < spec.ifaces.size(); ++b) {
    const std::string rlog = work + "/record" + (b ? std::to_string(b + 1) : "") + ".log";
    const pid_t recorder = spawn(
        {spec.bin_dir + "/mrm-trace", "record", "--can", spec.ifaces[b], "--out", bus_logs[b]},
        rlog);
    if (recorder < 0) {
      cleanup();
      *error = std::string("cannot start mrm-trace record: fork: ") + std::strerror(errno);
      return false;
    }
    recorders.push_back(recorder);
    // "mrm-trace record: recording IFACE to FILE" once its socket is bound:
    // the recording starts before the first frame of the run.
    if (wait_until_said(recorder, rlog, ": recording ", 10.0) == Ready::kExited) {
      recorders.pop_back();
      cleanup();
      *error = "mrm-trace record exited at once:" + tail(rlog);
      return false;
    }
  }
  // The modules first (they must hear SYNC 0), then the joints (they boot
  // pre-operational), then the master: it waits for every joint's
  // heartbeat, paces SYNC on the COMMANDs (lock-step) and starts the joints
  // after cycle 0, the moment the in-process runner does.
  // Both read the same bench on the same buses.
  const auto with_bench = [&](std::vector<std::string> head, std::vector<std::string> tail) {
    for (const std::string& a : {std::string("--can"), all_ifaces, std::string("--config"),
                                 spec.config_path, std::string("--situation"), spec.situation})
      head.push_back(a);
    head.insert(head.end(), tail.begin(), tail.end());
    return head;
  };
  std::vector<std::string> sim_args = with_bench(
      {spec.bin_dir + "/mrm-sim", "--modules-only"},
      {"--controller", spec.controller, "--out", work, "--quiet", "--stats", work + "/sim.json",
       // Its first SYNC comes after every joint is up (up to 120 s, below) and
       // the master has booted them (its node and start timeouts): mrm-sim's
       // default 30 s ran out while 12 joints started in a loaded UML.
       "--wait-first-sync", "300"});
  std::vector<std::string> master_args = with_bench(
      {spec.bin_dir + "/mrm-master", "run", "--lockstep"}, {"--stats", work + "/master.json"});
  if (spec.duration_s > 0) {
    for (auto* args : {&sim_args, &master_args}) {
      args->push_back("--duration");
      args->push_back(std::to_string(spec.duration_s));
    }
  }
  if (spec.seed) {
    sim_args.push_back("--seed");
    sim_args.push_back(std::to_string(spec.seed));
  }
  sim_args.insert(sim_args.end(), spec.sim_extra.begin(), spec.sim_extra.end());
  const pid_t sim = spawn(sim_args, work + "/sim.log");
  if (sim < 0) {
    cleanup();
    *error = std::string("cannot start mrm-sim: fork: ") + std::strerror(errno);
    return false;
  }
  auto stop_all = [&] {
    stop(sim);
    cleanup();
  };
  // "mrm-sim: modules ready on IFACE": its socket is open.
  if (wait_until_said(sim, work + "/sim.log", "modules ready", 10.0) != Ready::kSaid) {
    stop_all();
    *error = "mrm-sim did not get ready:" + tail(work + "/sim.log");
    return false;
  }
  for (int i = 1; i <= spec.joints; ++i) {
    const std::string log = work + "/joint" + std::to_string(i) + ".csv";
    logs.push_back(log);
    joints.push_back(spawn(
        {spec.bin_dir + "/mrm-joint", "--joint", std::to_string(i), "--can",
         spec.ifaces[spec.joint_bus.empty() ? 0 : static_cast<size_t>(spec.joint_bus[i - 1])],
         "--config", spec.config_path, "--situation", spec.situation, "--controller",
         spec.controller, "--log", log, "--stats", work + "/joint" + std::to_string(i) + ".json"},
        work + "/joint" + std::to_string(i) + ".log"));
  }
  for (pid_t p : joints) {
    if (p < 0) {
      stop_all();
      *error = std::string("cannot start mrm-joint: fork: ") + std::strerror(errno);
      return false;
    }
  }
  // Every joint up ("mrm-joint N: up on IFACE": socket bound, boot-up
  // heartbeat sent) before the master, whose boot timeout (10 s) guards a
  // missing node, not the joints' start-up: inside a loaded UML the 12th of
  // 12 joint processes came up 13 s after the first.
  for (size_t j = 0; j < joints.size(); ++j) {
    const std::string log = work + "/joint" + std::to_string(j + 1) + ".log";
    const Ready r = wait_until_said(joints[j], log, ": up on ", 120.0);
    if (r != Ready::kSaid) {
      stop_all();
      *error =
          "mrm-joint " + std::to_string(j + 1) +
          (r == Ready::kTimeout ? " did not come up in 120 s:" : " exited before it came up:") +
          tail(log);
      return false;
    }
  }
  master = spawn(master_args, work + "/master.log");
  if (master < 0) {
    stop_all();
    *error = std::string("cannot start mrm-master: fork: ") + std::strerror(errno);
    return false;
  }
  int status = -1;
  while ((status = wait_for(sim, 0.2)) == -1) {
    bool died = false;
    for (pid_t p : joints) {
      int st = 0;
      if (waitpid(p, &st, WNOHANG) == p) died = true;
    }
    int mst = 0;
    bool master_died = master > 0 && waitpid(master, &mst, WNOHANG) == master;
    if (master_died) {
      master = -1;
      // A master that ran its cycles and ended (status 0) is done, not dead:
      // on a loaded host it may end before mrm-sim has written its files.
      if (WIFEXITED(mst) && WEXITSTATUS(mst) == 0) master_died = false;
    }
    if ((spec.interrupted && spec.interrupted->load()) || died || master_died) {
      stop_all();
      *error = master_died ? "mrm-master exited early:" + tail(work + "/master.log")
               : died      ? "a joint process exited early:" + tail(work + "/joint1.log") +
                            tail(work + "/joint2.log")
                      : "interrupted";
      return false;
    }
  }
  // The master ends after the same number of cycles and sends every joint
  // to pre-operational; then the joints are stopped.
  if (master > 0 && wait_for(master, 10.0) == -1) {
    result->warnings.push_back("mrm-master did not end after the run's cycles");
  }
  cleanup();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *error = "mrm-sim failed (status " + std::to_string(WEXITSTATUS(status)) +
             "):" + tail(work + "/sim.log");
    return false;
  }
  if (!merge_x3(work + "/" + tag + ".csv", logs, spec.out_dir + "/" + tag + ".csv",
                &result->warnings, error)) {
    return false;
  }
  // The simulator's metrics of this run.
  std::ifstream mf(work + "/metrics.json");
  nlohmann::json list = nlohmann::json::parse(mf, nullptr, false);
  if (list.is_discarded() || !list.is_array() || list.empty()) {
    *error = "unreadable " + work + "/metrics.json";
    return false;
  }
  result->situation = spec.situation;
  result->controller = spec.controller;
  for (const auto& j : list) {
    sim::JointMetrics m;
    m.joint = j["joint"];
    for (const sim::MetricInfo& k : sim::joint_metric_table()) {
      if (k.member == &sim::JointMetrics::eso_disturbance_corr) continue;  // below
      if (!j.contains(k.name) || !j[k.name].is_number()) {
        *error = work + "/metrics.json: joint " + std::to_string(m.joint) + ": no number '" +
                 k.name + "'";
        return false;
      }
      m.*(k.member) = j[k.name];
    }
    m.eso_disturbance_corr = std::numeric_limits<double>::quiet_NaN();
    for (const auto& e : j["events"]) {
      sim::EventMetrics em;
      em.kind = e["kind"];
      em.start_s = e["start_s"];
      em.end_s = e["end_s"];
      em.peak_abs_pos_err_rad = e["peak_abs_pos_err_rad"];
      em.peak_abs_vel_err_rad_s = e["peak_abs_vel_err_rad_s"];
      em.recovery_s = e["recovery_s"];
      m.events.push_back(em);
    }
    result->joints.push_back(m);
    result->realtime_factor = j["realtime_factor"];
    result->simulated_s = j["simulated_s"];
    result->wall_s = j["wall_s"];
    result->seed = j["seed"];
  }
  // What each process counted. Anything a clean lock-step run never has is
  // an anomaly: warned, written to metrics.json, and the work folder stays.
  // The names: sim_bus/lockstep_runner.h (the in-process run reports the same).
  const std::vector<std::string>& joint_keys = sim::joint_anomaly_names();
  // One process's stats file: its counters taken, or a warning that it wrote none.
  const auto take_process = [&](const char* file, const char* who, const char* program,
                                const std::vector<std::string>& names) {
    std::ifstream in(work + "/" + file);
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      result->warnings.push_back(std::string(program) + ": no stats written");
      return nlohmann::json();
    }
    take_anomalies(who, j, names, &result->anomalies[who], &result->warnings);
    return j;
  };
  for (int i = 1; i <= spec.joints; ++i) {
    const std::string who = "joint" + std::to_string(i), name = "joint " + std::to_string(i);
    const nlohmann::json j =
        take_process((who + ".json").c_str(), who.c_str(), name.c_str(), joint_keys);
    if (j.is_object() && j.value("fault", "none") != "none")
      result->warnings.push_back(name + " ended in fault " + j.value("fault", std::string("?")));
  }
  take_process("sim.json", "sim", "mrm-sim", sim::sim_anomaly_names());
  const nlohmann::json master_stats =
      take_process("master.json", "master", "mrm-master", sim::master_anomaly_names());
  if (master_stats.is_object() && master_stats.value("phase", "") != "running")
    result->warnings.push_back("mrm-master ended " + master_stats.value("phase", std::string("?")) +
                               ", not running");
  for (size_t b = 0; record && b < spec.ifaces.size(); ++b) {
    // The last line: "mrm-trace record: N frames to F (D dropped by the kernel)"
    const std::string rlog = work + "/record" + (b ? std::to_string(b + 1) : "") + ".log";
    const std::string rl = read_text(rlog);
    unsigned long long frames = 0, dropped = 0;
    const size_t at = rl.rfind("mrm-trace record: ");
    if (at == std::string::npos || !fs::exists(bus_logs[b]) ||
        std::sscanf(rl.c_str() + at, "mrm-trace record: %llu frames to %*s (%llu dropped", &frames,
                    &dropped) != 2) {
      result->warnings.push_back("the recording of " + spec.ifaces[b] + " failed:" + tail(rlog));
    } else if (dropped) {
      result->warnings.push_back("the recording of " + spec.ifaces[b] + " lost " +
                                 std::to_string(dropped) + " frames (kernel drops)");
    }
  }
  // The in-process run of the same bench (a fraction of a second): the bus
  // run must equal it, cycle for cycle.
  {
    sim::BenchConfig bench;
    std::string cfg_error;
    const sim::Situation* sit =
        config::load_bench_situation(spec.config_path, spec.situation, &bench, &cfg_error);
    control::ControllerKind kind;
    if (!sit || !control::parse_controller_kind(spec.controller.c_str(), &kind)) {
      result->warnings.push_back("no in-process reference: " + cfg_error);
    } else {
      sim::RunSpec ref;
      ref.bench = &bench;
      ref.situation = sit;
      ref.controller = kind;
      ref.seed = spec.seed ? spec.seed : sit->seed;
      ref.duration_s = spec.duration_s;
      ref.csv_path = work + "/inproc.csv";
      const sim::RunResult r = sim::run_lockstep(ref);
      const long line =
          r.ok ? first_difference(ref.csv_path, spec.out_dir + "/" + tag + ".csv") : -1;
      if (line != 0) {
        std::string w = line < 0 ? "cannot compare with the in-process run"
                                 : "DIFFERS from the in-process run from cycle " +
                                       std::to_string(line - 2) + " on (CSV line " +
                                       std::to_string(line) + ")";
        if (record) {
          w += "; replay each joint: mrm-trace resim " + bus_log + " --config " + spec.config_path +
               " --situation " + spec.situation + " --controller " + spec.controller + " --joint N";
        }
        result->warnings.push_back(w);
      }
    }
  }
  if (result->warnings.empty()) {
    fs::remove_all(work, ec);
  } else {
    result->warnings.push_back("kept " + work);  // the evidence
  }
  return true;
}

}  // namespace mrm::lab
