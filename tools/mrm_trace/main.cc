// SPDX-License-Identifier: Apache-2.0
// mrm-trace: record, replay, decode and analyze candump logs of the joint bus.
//   mrm-trace record --can vcan0 --out run.log --duration 3
//   mrm-trace decode run.log
//   mrm-trace export --mcap run.mcap run.log
//   mrm-trace analyze run.log --situation delighting
//   mrm-trace resim run.log --situation delighting --controller adrc
//   mrm-trace busload --joints 3 --rate 1000
// Exit: 0 done, 1 the check of the subcommand failed (its --help says), 2 bad
// input, 3 CAN, 128 + signal when SIGHUP, SIGINT or SIGTERM stopped it.
#include <CLI/CLI.hpp>

#include "arm_config/config_search.h"
#include "cli/args.h"
#include "cli/parse.h"
#include "cli/ranges.h"
#include "tools/mrm_trace/commands.h"

namespace {

void add_bench(CLI::App* c, mrm::trace::BenchArgs* b, bool with_controller) {
  b->config = mrm::config::default_bench_config();
  c->add_option("--config", b->config, "bench file (YAML) the trace was recorded with")
      ->capture_default_str()
      ->check(mrm::cli::input_file(false));
  c->add_option("--situation", b->situation,
                "situation of the run (delighting, sadness, fusion, ...)")
      ->required();
  if (with_controller) {
    mrm::cli::add_choice(c, "--controller", &b->controller,
                         {"adrc", "baseline-sgn", "baseline-sat"}, "the joints' control law")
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
  using mrm::cli::add_number;
  using mrm::cli::input_file;
  using mrm::cli::output_file;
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
  record->add_option("--out", rec.out, "log file to write")->required()->check(output_file());
  // A log grows by ~40 bytes a frame, ~300 kB/s on a 2-joint bench at 1 kHz.
  add_number(record, "--duration", &rec.duration_s, {0, 86400, "s", true, "a day"},
             "seconds to record (default: until Ctrl-C)");
  add_number(record, "--count", &rec.count, {1, 1e12, "frames"},
             "stop after this many frames (like candump -n; default: no limit)");

  ReplayArgs rep;
  CLI::App* replay = app.add_subcommand("replay",
                                        "Send a log's frames on a CAN interface, with the "
                                        "original timing or as fast as possible.");
  replay->add_option("file", rep.file, "candump log")->required()->check(input_file(false));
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
      ->check(input_file(false));
  inject->add_option("--can", inj.iface, "CAN interface (vcan0, can0)")->required();
  inject->add_option("--log", inj.log, "write each sent injection here: NAME id#data sync N")
      ->check(output_file());
  add_number(inject, "--timeout", &inj.timeout_s, mrm::cli::kWaitSeconds,
             "give up after this many seconds without SYNC")
      ->capture_default_str();

  DecodeArgs dec;
  dec.dbc = mrm::config::default_dbc();
  CLI::App* decode = app.add_subcommand(
      "decode",
      "Print every frame decoded through the protocol codec (names, units, CRC, alive "
      "counter) and cross-checked against the DBC. Exit 1 if a frame has an unknown id, "
      "wrong length, bad CRC/field or the DBC disagrees; 2 on a malformed line.");
  decode->add_option("file", dec.file, "candump log, or - for stdin")
      ->required()
      ->check(input_file(true));
  decode->add_option("--dbc", dec.dbc, "DBC to cross-check against")
      ->capture_default_str()
      ->check(input_file(false));
  decode->add_flag("--no-dbc", dec.no_dbc, "skip the DBC cross-check");
  decode->add_flag("--quiet", dec.quiet, "no per-frame output (summary on stderr)");
  decode->add_flag("--stats", dec.stats, "print the decode rate (frames/s) on stderr");

  ExportArgs ex;
  ex.dbc = mrm::config::default_dbc();
  CLI::App* exportc = app.add_subcommand(
      "export",
      "Write a trace as an MCAP file (Foxglove Studio, the MCAP readers): every frame raw on "
      "/can/frames, every frame the codec accepts decoded on its JSON-schema channel "
      "(/joint<N>/sensor, ...). Exit 2 on a malformed line or no frames.");
  exportc->add_option("file", ex.file, "candump log, or - for stdin")->required();
  exportc->add_option("--mcap", ex.mcap, "MCAP file to write (OUT.tmp, then renamed)")->required();
  exportc->add_option("--dbc", ex.dbc, "DBC to cross-check against")->capture_default_str();
  exportc->add_flag("--no-dbc", ex.no_dbc, "skip the DBC cross-check");
  ex.bench.config = mrm::config::default_bench_config();
  exportc
      ->add_option("--config", ex.bench.config,
                   "bench file the trace was recorded with (for --situation)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  exportc->add_option("--situation", ex.bench.situation,
                      "re-run each joint's firmware on the frames: its tracking error, ESO "
                      "states (disturbance estimate), ... on /joint<N>/shadow");
  exportc->add_option("--controller", ex.bench.controller, "adrc | baseline-sgn | baseline-sat")
      ->capture_default_str();

  AnalyzeArgs an;
  CLI::App* analyze = app.add_subcommand(
      "analyze",
      "Turn a bench trace (SYNC/SENSOR/COMMAND) into per-cycle time series (measured q, "
      "tau_f, commanded tau) and tracking metrics against the situation's desired "
      "trajectory. The states are MEASURED (from the bus), not true.");
  analyze->add_option("file", an.file, "candump log, or - for stdin")
      ->required()
      ->check(input_file(true));
  add_bench(analyze, &an.bench, false);
  add_number(analyze, "--settle", &an.settle_s, {0, mrm::cli::kRunSeconds.max, "s"},
             "metrics from t >= this (mrm-lab: 5)")
      ->capture_default_str();
  analyze->add_option("--csv", an.csv, "write the time series here (t,q1,q_des1,qdot1,...)")
      ->check(output_file());
  analyze->add_option("--json", an.json, "write the metrics here")->check(output_file());
  analyze
      ->add_option("--expect", an.expect,
                   "check the metrics against thresholds in this JSON "
                   "(fails when worse, or more than better_factor better)")
      ->check(input_file(false));
  analyze->add_flag("--stats", an.stats, "print the analysis rate (frames/s) on stderr");
  analyze->add_option("--expect-key", an.expect_key, "entry of runs{} in the --expect file");

  ResimArgs rs;
  CLI::App* resimc = app.add_subcommand(
      "resim",
      "Re-run a joint's firmware over the recorded SYNC/NMT/SENSOR frames and compare its "
      "COMMAND, EMCY and STATUS frames with the recorded ones; prints the module's counters. "
      "Exit 0 identical, 1 different.");
  resimc->add_option("file", rs.file, "candump log, or - for stdin")
      ->required()
      ->check(input_file(true));
  add_bench(resimc, &rs.bench, true);
  add_number(resimc, "--joint", &rs.joint, mrm::cli::kNodeId,
             "joint N (default: every joint of the bench)");
  resimc->add_flag("--no-driver-model", rs.no_timestamps,
                   "do not take the driver's sensor-deadline / SYNC-timeout actions from the log");
  resimc
      ->add_option("--joint-stats", rs.joint_stats,
                   "the recorded joint's mrm-joint --stats JSON: its held, late, rejected and "
                   "fault counts must equal resim's (needs --joint)")
      ->check(input_file(false));

  SynthArgs sy;
  CLI::App* synth = app.add_subcommand(
      "synth",
      "Write the trace of an in-process bench run (the lock-step runner's firmware, "
      "endpoint and codec; synthetic timestamps): deterministic golden data.");
  synth->add_option("--out", sy.out, "log file to write")->required()->check(output_file());
  add_bench(synth, &sy.bench, true);
  // ~40 bytes a frame, (1 + 2 joints) frames a cycle: an hour of 12 joints is 3.6 GB.
  add_number(synth, "--duration", &sy.duration_s, mrm::cli::kRunSeconds, "simulated seconds")
      ->capture_default_str();
  add_number(synth, "--late-sensor", &sy.late_sensor_cycles, {0, 4294967295.0, "cycles"},
             "cycle K's SENSOR frames come after the joints' sensor deadline: they run K "
             "on held data first, as mrm-joint's lock-step driver does (repeatable)");
  synth
      ->add_option("--end", sy.end,
                   "what follows the last cycle: none | exit (each joint's amplifier-off as its "
                   "process stops, 0.5 s later) | sync-timeout (each joint's SYNC-timeout "
                   "reaction after sync_timeout_s, then the exit)")
      ->capture_default_str()
      ->check(mrm::cli::one_of({"none", "exit", "sync-timeout"}));

  BusloadArgs bl;
  CLI::App* busload = app.add_subcommand(
      "busload",
      "Bits on the wire and bus load (worst-case stuffing as canbusload) of a trace, or "
      "of a configuration, and the most joints a bus carries at a rate and load limit.");
  auto* bl_file = busload->add_option("file", bl.file, "candump log (omit: configuration only)")
                      ->check(input_file(true));
  auto* bl_config =
      busload
          ->add_option("--config", bl.config,
                       "plan this bench's buses (its bus: section): load per bus, classic and "
                       "FD, at its rate and bit rates; exit 1 when a bus is above its load limit")
          ->check(input_file(false))
          ->excludes(bl_file);
  // With --config the bench gives the rates: a flag for them would be ignored.
  for (CLI::Option* o :
       {add_number(busload, "--bitrate", &bl.bitrate, mrm::cli::kBitRate,
                   "nominal / arbitration bit rate"),
        add_number(busload, "--fd-data-bitrate", &bl.fd_data_bitrate, mrm::cli::kFdDataBitRate,
                   "CAN FD data-phase bit rate"),
        add_number(busload, "--rate", &bl.rate_hz, {1, 100e3, "Hz"}, "control rate"),
        add_number(busload, "--status-rate", &bl.status_hz, {0, 1000, "Hz"},
                   "STATUS + heartbeat rate per joint"),
        add_number(busload, "--limit", &bl.limit, {0, 1, "", true, "a fraction of the bus"},
                   "load limit")}) {
    o->capture_default_str()->excludes(bl_config);
  }
  add_number(busload, "--joints", &bl.joints, mrm::cli::kNodeId, "joints to show")
      ->excludes(bl_config);
  // The shortest window holds a frame (~50 us at 1 Mbit/s) many times over.
  add_number(busload, "--window", &bl.window_s, {1e-3, 3600, "s"},
             "window of the peak load of a trace")
      ->capture_default_str()
      ->excludes(bl_config);

  IdentifyArgs ida;
  ida.config = mrm::config::default_bench_config();
  CLI::App* identify = app.add_subcommand("identify", kIdentifyAbout);
  identify->add_option("file", ida.file, "candump log")->required()->check(input_file(false));
  identify->add_option("--config", ida.config, "bench file: the joints' gear ratios and period")
      ->capture_default_str()
      ->check(input_file(false));
  identify->add_option("--out", ida.out, "output directory")->capture_default_str();

  app.footer(
      "Exit status: 0 done, 1 the subcommand's check failed (its --help says which), 2 bad input, "
      "3 CAN, 128 + signal when SIGHUP, SIGINT or SIGTERM stopped it.");
  MRM_CLI_PARSE(app, argc, argv);
  if (identify->parsed()) return run_identify(ida);
  if (record->parsed()) return run_record(rec);
  if (replay->parsed()) return run_replay(rep);
  if (inject->parsed()) return run_inject(inj);
  if (decode->parsed()) return run_decode(dec);
  if (exportc->parsed()) return run_export(ex);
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
