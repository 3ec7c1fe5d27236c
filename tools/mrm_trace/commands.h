// SPDX-License-Identifier: Apache-2.0
// The subcommands of mrm-trace, one function each (main.cc only parses the
// command line). Return value: the process exit status.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mrm::trace {

struct RecordArgs {
  std::string iface, out;
  double duration_s = 0.0;  // 0: until SIGINT / SIGTERM
  uint64_t count = 0;       // 0: no limit; else stop after this many frames
  bool fd = true;
};
int run_record(const RecordArgs& a);

struct ReplayArgs {
  std::string file, iface;
  std::vector<std::string> maps;  // "TX=LOG" as canplayer
  bool fast = false;
};
int run_replay(const ReplayArgs& a);

struct InjectArgs {
  std::string plan, iface, log;
  double timeout_s = 30.0;  // give up after this long without a SYNC
};
int run_inject(const InjectArgs& a);

struct DecodeArgs {
  std::string file, dbc;
  bool quiet = false, stats = false, no_dbc = false;
  int max_listed = 20;
};
int run_decode(const DecodeArgs& a);

struct BenchArgs {  // the bench a trace was recorded on
  std::string config, situation, controller = "adrc";
  uint64_t seed = 0;
};

struct ExportArgs {
  std::string file, mcap, dbc;
  bool no_dbc = false;
  BenchArgs bench;  // with a situation: the shadow channels too
};
int run_export(const ExportArgs& a);

struct AnalyzeArgs {
  std::string file;
  BenchArgs bench;
  double settle_s = 5.0;
  std::string csv, json, expect, expect_key;
  bool stats = false;
};
int run_analyze(const AnalyzeArgs& a);

struct ResimArgs {
  std::string file;
  BenchArgs bench;
  int joint = 0;  // 0: every joint of the bench
  bool no_timestamps = false;
  std::string joint_stats;  // mrm-joint --stats JSON of the recorded joint (needs --joint)
};
int run_resim(const ResimArgs& a);

struct SynthArgs {
  std::string out;
  BenchArgs bench;
  double duration_s = 1.0;
  std::vector<uint32_t> late_sensor_cycles;
  std::string end = "none";
};
int run_synth(const SynthArgs& a);

struct IdentifyArgs {
  std::string file, config, out = "identified";
};
int run_identify(const IdentifyArgs& a);

struct BusloadArgs {
  std::string file;    // "" = configuration only
  std::string config;  // a bench file: plan its buses (bus: section)
  double bitrate = 1e6, fd_data_bitrate = 5e6;
  int joints = 0;
  double rate_hz = 1000.0, limit = 0.7, status_hz = 10.0;
  double window_s = 0.1;
};
int run_busload(const BusloadArgs& a);

}  // namespace mrm::trace
