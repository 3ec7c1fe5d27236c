// SPDX-License-Identifier: Apache-2.0
// mrm-trace: record, replay, decode and analyze candump logs of the joint bus.
//   mrm-trace record --can vcan0 --out run.log --duration 3
//   mrm-trace decode run.log
//   mrm-trace analyze run.log --situation delighting
//   mrm-trace resim run.log --situation delighting --controller adrc
//   mrm-trace busload --joints 3 --rate 1000
#include <CLI/CLI.hpp>

#include "arm_config/config_search.h"
#include "tools/mrm_trace/commands.h"

namespace {

void add_bench(CLI::App* c, mrm::trace::BenchArgs* b, bool with_controller) {
  b->config = mrm::config::default_bench_config();
  c->add_option("--config", b->config, "bench file (YAML) the trace was recorded with")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  c->add_option("--situation", b->situation,
                "situation of the run (delighting, sadness, fusion, ...)")
      ->required();
  if (with_controller) {
    c->add_option("--controller", b->controller, "adrc | baseline-sgn | baseline-sat")
        ->capture_default_str();
  }
  c->add_option("--seed", b->seed, "seed of the run (default: the situation's)");
}

constexpr const char* kIdentifyAbout =
    "Identify each module from an identification trace (mrm-lab identify): friction bf, fc, "
    "fs, f_tau and the stiction velocity, the torque sensor's bias, the motor-side inertia by "
    "posture, with 95 % intervals; writes DIR/controller.yaml (the joints' controller: "
    "sections) and DIR/report.md with the Stribeck curves.";

}  // namespace

int main(int argc, char** argv) {
  using namespace mrm::trace;
  CLI::App app{
      "mrm-trace: record, replay, decode and analyze candump logs of the joint bus "
      "(firmware/protocol/PROTOCOL.md, config/mrm.dbc)."};
  app.require_subcommand(1);

  RecordArgs rec;
  CLI::App* record = app.add_subcommand("record",
                                        "Record a CAN interface to a candump log "
                                        "(`(sec.usec) iface id#data`, FD `##`), written "
                                        "atomically (FILE.tmp, then renamed).");
  record->add_option("--can", rec.iface, "CAN interface (vcan0, can0)")->required();
  record->add_option("--out", rec.out, "log file to write")->required();
  record->add_option("--duration", rec.duration_s, "seconds to record (default: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  // Checked as text: CLI11 reads "-1" into an unsigned as 2^64 - 1 (no limit).
  record
      ->add_option("--count", rec.count,
                   "stop after this many frames (like candump -n; default 0: no limit)")
      ->check(CLI::Validator(
          [](std::string& v) {
            return !v.empty() && v.find_first_not_of("0123456789") == std::string::npos
                       ? std::string()
                       : "'" + v + "' is not a whole number >= 0";
          },
          "N"));

  ReplayArgs rep;
  CLI::App* replay = app.add_subcommand("replay",
                                        "Send a log's frames on a CAN interface, with the "
                                        "original timing or as fast as possible.");
  replay->add_option("file", rep.file, "candump log")->required()->check(CLI::ExistingFile);
  replay->add_option("--can", rep.iface, "interface to send on (default: the one in the log)");
  replay->add_option("--map", rep.maps,
                     "TX=LOG as canplayer: frames logged on LOG go out on TX "
                     "(repeatable; unmapped interfaces are skipped)");
  replay->add_flag("--fast", rep.fast, "ignore timestamps: send as fast as possible");

  InjectArgs inj;
  CLI::App* inject = app.add_subcommand(
      "inject",
      "Send frames at given SYNC counters (a plan file: `SYNC NAME FRAME` per line, FRAME a "
      "literal id#data, replay:ID or badcrc:ID for the last frame seen on ID): fault "
      "injection at the same cycles on any host. Exit 0 when every line was sent.");
  inject->add_option("plan", inj.plan, "plan file (trace/inject_plan.h)")
      ->required()
      ->check(CLI::ExistingFile);
  inject->add_option("--can", inj.iface, "CAN interface (vcan0, can0)")->required();
  inject->add_option("--log", inj.log, "write each sent injection here: NAME id#data sync N");
  inject->add_option("--timeout", inj.timeout_s, "give up after this many seconds without SYNC")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  DecodeArgs dec;
  dec.dbc = mrm::config::default_dbc();
  CLI::App* decode = app.add_subcommand(
      "decode",
      "Print every frame decoded through the protocol codec (names, units, CRC, alive "
      "counter) and cross-checked against the DBC. Exit 1 if a frame has an unknown id, "
      "wrong length, bad CRC/field or the DBC disagrees; 2 on a malformed line.");
  decode->add_option("file", dec.file, "candump log, or - for stdin")->required();
  decode->add_option("--dbc", dec.dbc, "DBC to cross-check against")->capture_default_str();
  decode->add_flag("--no-dbc", dec.no_dbc, "skip the DBC cross-check");
  decode->add_flag("--quiet", dec.quiet, "no per-frame output (summary on stderr)");
  decode->add_flag("--stats", dec.stats, "print the decode rate (frames/s) on stderr");

  AnalyzeArgs an;
  CLI::App* analyze = app.add_subcommand(
      "analyze",
      "Turn a bench trace (SYNC/SENSOR/COMMAND) into per-cycle time series (measured q, "
      "tau_f, commanded tau) and tracking metrics against the situation's desired "
      "trajectory. The states are MEASURED (from the bus), not true.");
  analyze->add_option("file", an.file, "candump log, or - for stdin")->required();
  add_bench(analyze, &an.bench, false);
  analyze->add_option("--settle", an.settle_s, "metrics from t >= this [s] (mrm-lab: 5)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  analyze->add_option("--csv", an.csv, "write the time series here (t,q1,q_des1,qdot1,...)");
  analyze->add_option("--json", an.json, "write the metrics here");
  analyze->add_option("--expect", an.expect,
                      "check the metrics against thresholds in this JSON "
                      "(fails when worse, or more than better_factor better)");
  analyze->add_flag("--stats", an.stats, "print the analysis rate (frames/s) on stderr");
  analyze->add_option("--expect-key", an.expect_key, "entry of runs{} in the --expect file");

  ResimArgs rs;
  CLI::App* resimc = app.add_subcommand(
      "resim",
      "Re-run a joint's firmware over the recorded SYNC/NMT/SENSOR frames and compare its "
      "COMMAND, EMCY and STATUS frames with the recorded ones; prints the module's counters. "
      "Exit 0 identical, 1 different.");
  resimc->add_option("file", rs.file, "candump log, or - for stdin")->required();
  add_bench(resimc, &rs.bench, true);
  resimc->add_option("--joint", rs.joint, "joint N (default: every joint of the bench)")
      ->check(CLI::Range(1, 63));
  resimc->add_flag("--no-driver-model", rs.no_timestamps,
                   "do not take the driver's sensor-deadline / SYNC-timeout actions from the log");
  resimc
      ->add_option("--joint-stats", rs.joint_stats,
                   "the recorded joint's mrm-joint --stats JSON: its held, late, rejected and "
                   "fault counts must equal resim's (needs --joint)")
      ->check(CLI::ExistingFile);

  SynthArgs sy;
  CLI::App* synth = app.add_subcommand(
      "synth",
      "Write the trace of an in-process bench run (the lock-step runner's firmware, "
      "endpoint and codec; synthetic timestamps): deterministic golden data.");
  synth->add_option("--out", sy.out, "log file to write")->required();
  add_bench(synth, &sy.bench, true);
  synth->add_option("--duration", sy.duration_s, "simulated seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  synth
      ->add_option("--late-sensor", sy.late_sensor_cycles,
                   "cycle K's SENSOR frames come after the joints' sensor deadline: they run K "
                   "on held data first, as mrm-joint's lock-step driver does (repeatable)")
      ->check(CLI::NonNegativeNumber);
  synth
      ->add_option("--end", sy.end,
                   "what follows the last cycle: none | exit (each joint's amplifier-off as its "
                   "process stops, 0.5 s later) | sync-timeout (each joint's SYNC-timeout "
                   "reaction after sync_timeout_s, then the exit)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "exit", "sync-timeout"}));

  BusloadArgs bl;
  CLI::App* busload = app.add_subcommand(
      "busload",
      "Bits on the wire and bus load (worst-case stuffing as canbusload) of a trace, or "
      "of a configuration, and the most joints a bus carries at a rate and load limit.");
  auto* bl_file = busload->add_option("file", bl.file, "candump log (omit: configuration only)");
  busload
      ->add_option("--config", bl.config,
                   "plan this bench's buses (its bus: section): load per bus, classic and FD, "
                   "at its rate and bit rates; exit 1 when a bus is above its load limit")
      ->check(CLI::ExistingFile)
      ->excludes(bl_file);
  busload->add_option("--bitrate", bl.bitrate, "nominal / arbitration bit rate [bit/s]")
      ->capture_default_str();
  busload->add_option("--fd-data-bitrate", bl.fd_data_bitrate, "CAN FD data-phase bit rate [bit/s]")
      ->capture_default_str();
  busload->add_option("--joints", bl.joints, "joints to show")->check(CLI::Range(1, 63));
  busload->add_option("--rate", bl.rate_hz, "control rate [Hz]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  busload->add_option("--status-rate", bl.status_hz, "STATUS + heartbeat rate per joint [Hz]")
      ->capture_default_str();
  busload->add_option("--limit", bl.limit, "load limit (fraction)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  busload->add_option("--window", bl.window_s, "window of the peak load of a trace [s]")
      ->capture_default_str();

  IdentifyArgs ida;
  ida.config = mrm::config::default_bench_config();
  CLI::App* identify = app.add_subcommand("identify", kIdentifyAbout);
  identify->add_option("file", ida.file, "candump log")->required()->check(CLI::ExistingFile);
  identify->add_option("--config", ida.config, "bench file: the joints' gear ratios and period")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  identify->add_option("--out", ida.out, "output directory")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (identify->parsed()) return run_identify(ida);
  if (record->parsed()) return run_record(rec);
  if (replay->parsed()) return run_replay(rep);
  if (inject->parsed()) return run_inject(inj);
  if (decode->parsed()) return run_decode(dec);
  if (analyze->parsed()) {
    if (!an.expect.empty() && an.expect_key.empty()) {
      std::fprintf(stderr, "mrm-trace analyze: --expect needs --expect-key\n");
      return 2;
    }
    return run_analyze(an);
  }
  if (resimc->parsed()) return run_resim(rs);
  if (synth->parsed()) return run_synth(sy);
  return run_busload(bl);
}
