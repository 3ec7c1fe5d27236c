// SPDX-License-Identifier: Apache-2.0
// The counter tables (firmware/util/counter_table.h) against their consumers:
// every row visited once with its own field's value, the processes' JSON keys
// and printouts exactly what tests and scripts read (the hand-written listings
// the tables replaced are the oracles here), and the anomaly lists of the
// in-process and the bus runs. Every field gets a distinct value, so a row
// that reads another row's field fails.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "firmware/module/module_counters.h"
#include "firmware/protocol/e2e.h"
#include "firmware/protocol/wire_format.h"
#include "firmware/util/counter_line.h"
#include "master/master_loops.h"
#include "sim_bus/lockstep_runner.h"
#include "sim_bus/sim_bus_counters.h"
#include "sim_bus/sim_endpoint.h"
#include "tests/support/capture_port.h"
#include "tests/support/shipped_bench.h"

namespace mrm {
namespace {

using Values = std::map<std::string, uint64_t>;

// Row i of a table gets first + i.
#define MRM_TEST_DISTINCT(name, ...) c.name = v++;
module::ModuleCounters module_counters(uint64_t v) {
  module::ModuleCounters c;
  MRM_MODULE_COUNTERS(MRM_TEST_DISTINCT)
  return c;
}
CanCounters can_counters(uint64_t v) {
  CanCounters c;
  MRM_CAN_COUNTERS(MRM_TEST_DISTINCT)
  return c;
}
sim::EndpointCounters endpoint_counters(uint64_t v) {
  sim::EndpointCounters c;
  MRM_ENDPOINT_COUNTERS(MRM_TEST_DISTINCT)
  return c;
}
sim::SimBusCounters sim_bus_counters(uint64_t v) {
  sim::SimBusCounters c;
  MRM_SIM_BUS_COUNTERS(MRM_TEST_DISTINCT)
  return c;
}
master::MasterStats master_stats(uint64_t v) {
  master::MasterStats c;
  MRM_MASTER_COUNTERS(MRM_TEST_DISTINCT)
  return c;
}
#undef MRM_TEST_DISTINCT

// The rows of the tables no consumer lists by row.
constexpr CounterInfo kEndpointRows[] = {MRM_ENDPOINT_COUNTERS(MRM_COUNTER_ROW)};
constexpr CounterInfo kSimBusRows[] = {MRM_SIM_BUS_COUNTERS(MRM_COUNTER_ROW)};

// What the processes do with a visit: JSON key = name, one value each.
template <typename Visit>
Values collect(Visit visit, int* duplicates) {
  Values m;
  *duplicates = 0;
  visit([&](const CounterInfo& k, uint64_t v) {
    if (!m.emplace(k.name, v).second) ++*duplicates;
  });
  return m;
}

// The same, where each key must come once.
template <typename Visit>
Values collect_once(Visit visit) {
  int dup = 0;
  Values m = collect(visit, &dup);
  EXPECT_EQ(dup, 0);
  return m;
}

// The printout of a visit (CounterLine, as the processes print).
template <typename Visit>
std::string printout(Visit visit) {
  CounterLine line;
  visit([&](const CounterInfo& k, uint64_t v) { line.add(k, v); });
  return line.c_str();
}

std::set<std::string> keys(const Values& m) {
  std::set<std::string> s;
  for (const auto& [k, v] : m) s.insert(k);
  return s;
}

// The rows visited in their order, each with the row's own field.
template <typename Counters, size_t N>
void expect_rows_visited(const Counters& c, const CounterInfo (&rows)[N], uint64_t first) {
  size_t i = 0;
  for_each_counter(c, [&](const CounterInfo& k, uint64_t v) {
    ASSERT_LT(i, N);
    EXPECT_STREQ(k.name, rows[i].name);
    EXPECT_EQ(v, first + i) << k.name;
    ++i;
  });
  EXPECT_EQ(i, N);
}

// Each struct is its table: one uint64_t per row, visited in the rows' order
// with the row's own field.
template <typename Counters, size_t N>
void expect_rows_are_fields(const Counters& c, const CounterInfo (&rows)[N], uint64_t first) {
  static_assert(sizeof(Counters) == N * sizeof(uint64_t), "a field that is no row");
  expect_rows_visited(c, rows, first);
}

TEST(CounterTables, EveryRowIsItsOwnField) {
  expect_rows_are_fields(module_counters(100), module::kModuleCounterRows, 100);
  expect_rows_are_fields(can_counters(200), kCanCounterRows, 200);
  expect_rows_are_fields(endpoint_counters(300), kEndpointRows, 300);
  expect_rows_are_fields(sim_bus_counters(400), kSimBusRows, 400);
  // MasterStats holds the loop's timing besides its rows.
  expect_rows_visited(master_stats(500), master::kMasterCounterRows, 500);
}

TEST(CounterTables, ValueAndRowByName) {
  const module::ModuleCounters c = module_counters(1);
  EXPECT_EQ(counter_value(c, "cycles"), c.cycles);
  EXPECT_EQ(counter_value(c, "missed_periods"), c.missed_periods);
  EXPECT_EQ(counter_value(c, "no_such_counter"), 0u);
  ASSERT_NE(find_counter(module::kModuleCounterRows, "held_cycles"), nullptr);
  EXPECT_STREQ(display_name(*find_counter(module::kModuleCounterRows, "held_cycles")), "held");
  EXPECT_STREQ(display_name(*find_counter(module::kModuleCounterRows, "faults")), "faults");
  EXPECT_EQ(find_counter(module::kModuleCounterRows, "held"), nullptr);
}

// mrm-joint --stats: the module's counters and the socket's, the socket's
// bus_off. The listing is the one mrm-joint wrote by hand.
TEST(CounterTables, JointStatsJson) {
  const module::ModuleCounters c = module_counters(1);
  const CanCounters p = can_counters(1000);
  const Values got = collect_once([&](auto f) { module::for_each_joint_counter(c, p, f); });
  const Values want = {{"cycles", c.cycles},
                       {"held_cycles", c.held_cycles},
                       {"rejected_frames", c.rejected_frames},
                       {"bad_crc", c.bad_crc},
                       {"bad_length", c.bad_length},
                       {"stale", c.stale},
                       {"bad_field", c.bad_field},
                       {"unknown_id", c.unknown_id},
                       {"late", c.late},
                       {"foreign_frames", c.foreign_frames},
                       {"auth_failed", c.auth_failed},
                       {"commands_sent", c.commands_sent},
                       {"tx_failures", c.tx_failures},
                       {"faults", c.faults},
                       {"syncs", c.syncs},
                       {"local_ticks", c.local_ticks},
                       {"stale_syncs", c.stale_syncs},
                       {"sync_restarts", c.sync_restarts},
                       {"late_syncs", c.late_syncs},
                       {"missed_periods", c.missed_periods},
                       {"rx_overflow", p.rx_overflow},
                       {"tx_queue_full", p.tx_queue_full},
                       {"tx_errors", p.tx_errors},
                       {"bus_off", p.bus_off}};
  EXPECT_EQ(got, want);
}

TEST(CounterTables, JointPrintout) {
  const module::ModuleCounters c = module_counters(1);
  const CanCounters p = can_counters(1000);
  char want[1024];
  std::snprintf(want, sizeof want,
                " cycles=%llu held=%llu rejected=%llu (crc=%llu "
                "len=%llu stale=%llu field=%llu unknown=%llu) late=%llu foreign=%llu auth=%llu "
                "commands=%llu "
                "tx_fail=%llu "
                "rx_overflow=%llu tx_queue_full=%llu tx_errors=%llu bus_off=%llu stale_syncs=%llu "
                "sync_restarts=%llu late_syncs=%llu missed_periods=%llu",
                (unsigned long long)c.cycles, (unsigned long long)c.held_cycles,
                (unsigned long long)c.rejected_frames, (unsigned long long)c.bad_crc,
                (unsigned long long)c.bad_length, (unsigned long long)c.stale,
                (unsigned long long)c.bad_field, (unsigned long long)c.unknown_id,
                (unsigned long long)c.late, (unsigned long long)c.foreign_frames,
                (unsigned long long)c.auth_failed, (unsigned long long)c.commands_sent,
                (unsigned long long)c.tx_failures, (unsigned long long)p.rx_overflow,
                (unsigned long long)p.tx_queue_full, (unsigned long long)p.tx_errors,
                (unsigned long long)p.bus_off, (unsigned long long)c.stale_syncs,
                (unsigned long long)c.sync_restarts, (unsigned long long)c.late_syncs,
                (unsigned long long)c.missed_periods);
  EXPECT_EQ(printout([&](auto f) { module::for_each_joint_counter(c, p, f); }), want);
}

// mrm-sim --stats and its last line: the amplifiers' counters, then the bus's.
TEST(CounterTables, SimStatsJsonAndPrintout) {
  const sim::EndpointCounters c = endpoint_counters(1);
  const sim::SimBusCounters b = sim_bus_counters(100);
  const Values got = collect_once([&](auto f) { sim::for_each_sim_counter(c, b, f); });
  const Values want = {{"commands_ok", c.commands_ok},
                       {"rejected", c.rejected},
                       {"bad_crc", c.bad_crc},
                       {"bad_length", c.bad_length},
                       {"stale", c.stale},
                       {"bad_field", c.bad_field},
                       {"unknown_id", c.unknown_id},
                       {"late", c.late},
                       {"missed", c.missed},
                       {"doubled", c.doubled},
                       {"repeated_syncs", b.repeated_syncs},
                       {"lost_syncs", b.lost_syncs},
                       {"implausible", c.implausible},
                       {"watchdog_trips", c.watchdog_trips},
                       {"auth_failed", c.auth_failed},
                       {"lockstep_timeouts", b.lockstep_timeouts},
                       {"realtime_overruns", b.realtime_overruns},
                       {"tx_fail", b.tx_fail},
                       {"rx_overflow", b.rx_overflow},
                       {"bus_off", b.bus_off},
                       {"sync_mismatches", b.sync_mismatches},
                       {"sync_overflows", b.sync_overflows}};
  EXPECT_EQ(got, want);

  const auto n = [](uint64_t v) { return std::to_string(v); };
  const std::string text =
      " commands ok=" + n(c.commands_ok) + " rejected=" + n(c.rejected) + " (crc=" + n(c.bad_crc) +
      " len=" + n(c.bad_length) + " stale=" + n(c.stale) + " field=" + n(c.bad_field) +
      " unknown=" + n(c.unknown_id) + ") late=" + n(c.late) + " missed=" + n(c.missed) +
      " doubled=" + n(c.doubled) + " implausible=" + n(c.implausible) +
      " watchdog_trips=" + n(c.watchdog_trips) + " auth=" + n(c.auth_failed) +
      " lockstep_timeouts=" + n(b.lockstep_timeouts) +
      " realtime_overruns=" + n(b.realtime_overruns) + " tx_fail=" + n(b.tx_fail) +
      " rx_overflow=" + n(b.rx_overflow) + " bus_off=" + n(b.bus_off);
  EXPECT_EQ(printout([&](auto f) { sim::for_each_sim_counter(c, b, f); }), text);
}

TEST(CounterTables, MasterStatsJson) {
  const master::MasterStats s = master_stats(1);
  const Values got = collect_once([&](auto f) { master::for_each_counter(s, f); });
  const Values want = {{"syncs", s.syncs},
                       {"sync_tx_failures", s.sync_tx_failures},
                       {"nmt_tx_failures", s.nmt_tx_failures},
                       {"lockstep_timeouts", s.lockstep_timeouts},
                       {"frames", s.frames},
                       {"rx_errors", s.rx_errors}};
  EXPECT_EQ(got, want);
}

std::set<std::string> as_set(const std::vector<std::string>& v) {
  return std::set<std::string>(v.begin(), v.end());
}

// The anomaly lists the in-process runner and mrm-lab --bus share: the sets
// they were when written by hand, each name once, and every name a key of
// its process's stats (mrm-lab reads them from there).
TEST(CounterTables, AnomalyNames) {
  const std::vector<std::string>& joint = sim::joint_anomaly_names();
  EXPECT_EQ(as_set(joint).size(), joint.size());
  EXPECT_EQ(as_set(joint),
            (std::set<std::string>{"held_cycles", "late", "foreign_frames", "auth_failed",
                                   "rejected_frames", "tx_failures", "faults", "rx_overflow",
                                   "tx_queue_full", "tx_errors", "bus_off", "stale_syncs",
                                   "sync_restarts", "late_syncs", "missed_periods"}));
  const std::vector<std::string>& sim = sim::sim_anomaly_names();
  EXPECT_EQ(as_set(sim).size(), sim.size());
  EXPECT_EQ(as_set(sim),
            (std::set<std::string>{"late", "rejected", "missed", "doubled", "watchdog_trips",
                                   "lockstep_timeouts", "tx_fail", "rx_overflow", "sync_mismatches",
                                   "sync_overflows", "repeated_syncs", "lost_syncs", "implausible",
                                   "auth_failed"}));
  EXPECT_EQ(as_set(sim::master_anomaly_names()),
            (std::set<std::string>{"lockstep_timeouts", "sync_tx_failures", "nmt_tx_failures"}));

  int dup = 0;
  const std::set<std::string> joint_stats = keys(collect(
      [](auto f) { module::for_each_joint_counter(module::ModuleCounters{}, CanCounters{}, f); },
      &dup));
  for (const std::string& k : joint) EXPECT_TRUE(joint_stats.count(k)) << k;
  const std::set<std::string> sim_stats = keys(collect(
      [](auto f) { sim::for_each_sim_counter(sim::EndpointCounters{}, sim::SimBusCounters{}, f); },
      &dup));
  for (const std::string& k : sim) EXPECT_TRUE(sim_stats.count(k)) << k;
  const std::set<std::string> master_stats_keys =
      keys(collect([](auto f) { master::for_each_counter(master::MasterStats{}, f); }, &dup));
  for (const std::string& k : sim::master_anomaly_names())
    EXPECT_TRUE(master_stats_keys.count(k)) << k;
}

// The in-process run's anomalies: the modules' and the amplifiers' values
// under their names, the counts only a bus has 0.
TEST(CounterTables, InProcessAnomalies) {
  const module::ModuleCounters c1 = module_counters(1), c2 = module_counters(1000);
  const sim::EndpointCounters e = endpoint_counters(5000);
  const auto a = sim::bus_anomalies({c1, c2}, e);
  ASSERT_EQ(a.size(), 4u);
  const Values want1 = {{"held_cycles", c1.held_cycles},
                        {"late", c1.late},
                        {"foreign_frames", c1.foreign_frames},
                        {"auth_failed", c1.auth_failed},
                        {"rejected_frames", c1.rejected_frames},
                        {"tx_failures", c1.tx_failures},
                        {"faults", c1.faults},
                        {"rx_overflow", 0},
                        {"tx_queue_full", 0},
                        {"tx_errors", 0},
                        {"bus_off", c1.bus_off},
                        {"stale_syncs", c1.stale_syncs},
                        {"sync_restarts", c1.sync_restarts},
                        {"late_syncs", c1.late_syncs},
                        {"missed_periods", c1.missed_periods}};
  EXPECT_EQ(a.at("joint1"), want1);
  EXPECT_EQ(a.at("joint2").at("held_cycles"), c2.held_cycles);
  // clang-format off
  const Values want_sim = {{"late", e.late}, {"rejected", e.rejected}, {"missed", e.missed},
                           {"doubled", e.doubled}, {"watchdog_trips", e.watchdog_trips}, {"auth_failed", e.auth_failed},
                           {"lockstep_timeouts", 0}, {"tx_fail", 0}, {"rx_overflow", 0},
                           {"sync_mismatches", 0}, {"sync_overflows", 0}, {"repeated_syncs", 0},
                           {"lost_syncs", 0}, {"implausible", e.implausible}};
  // clang-format on
  EXPECT_EQ(a.at("sim"), want_sim);
  EXPECT_EQ(a.at("master"),
            (Values{{"lockstep_timeouts", 0}, {"sync_tx_failures", 0}, {"nmt_tx_failures", 0}}));
}

// A row's causes (kCause rows after it) add up to it, and each was seen.
template <typename Counters>
void expect_causes_add_up(const Counters& c) {
  const char* parent = nullptr;
  uint64_t parent_value = 0, sum = 0;
  for_each_counter(c, [&](const CounterInfo& k, uint64_t v) {
    if (k.kind == CounterKind::kCause) {
      EXPECT_GE(v, 1u) << k.name << ": no frame refused for this cause";
      sum += v;
      return;
    }
    if (parent != nullptr && sum > 0) {
      EXPECT_EQ(parent_value, sum) << parent;
    }
    parent = k.name;
    parent_value = v;
    sum = 0;
  });
}

// The refusals of one valid frame `f` (sent first) that a sender of its kind
// can get wrong: the CRC, a short length, the same alive counter again, a
// reserved flag under a fresh CRC. `handle` takes each frame in turn.
template <typename Handle>
void send_bad_copies(const CanFrame& f, Handle handle, uint8_t short_len, size_t crc_byte,
                     size_t alive_byte, uint8_t reserved_flag) {
  handle(f);
  CanFrame bad = f;
  bad.data[crc_byte] ^= 0x5A;
  handle(bad);
  bad = f;
  bad.len = short_len;
  handle(bad);
  handle(f);  // the same alive counter again
  bad = f;
  bad.data[alive_byte] |= reserved_flag;
  bad.data[crc_byte] = e2e_crc(bad.id, bad.data, crc_byte);
  handle(bad);
}

// One frame refused for each cause: the wrong CRC, length, alive counter,
// field and id, each counted under its cause and in the rejections.
TEST(CounterTables, JointModuleRejectionsAddUp) {
  sim::BenchConfig bench;
  ASSERT_TRUE(test::LoadShippedBench(&bench));
  const module::JointModuleConfig cfg = test::ShippedJoint1(bench);
  test::CapturePort port;
  module::JointModule m(cfg, &port);
  m.boot();
  CanFrame f;
  ASSERT_EQ(encode_sync(SyncMsg{1}, &f), EncodeResult::kOk);
  m.hrt_handle_frame(f);
  SensorMsg s;
  s.cycle = cycle_byte(1);
  ASSERT_EQ(encode_sensor(cfg.node, s, &f), EncodeResult::kOk);
  // The first is the cycle's sample.
  send_bad_copies(
      f, [&](const CanFrame& g) { m.hrt_handle_frame(g); }, 7, wire::kSensorCrcByte,
      wire::kSensorAliveByte, wire::kSensorFlagReserved);
  CanFrame bad = f;
  bad.id = 0x123;
  m.hrt_handle_frame(bad);
  const module::ModuleCounters& c = m.counters();
  EXPECT_EQ(c.rejected_frames, 5u);
  expect_causes_add_up(c);
}

TEST(CounterTables, EndpointRejectionsAddUp) {
  sim::SimEndpoint e(2, 10);
  e.hrt_sync_frame(1);
  CommandMsg cmd;
  cmd.cycle = cycle_byte(1);
  CanFrame f;
  ASSERT_EQ(encode_command(1, cmd, &f), EncodeResult::kOk);
  send_bad_copies(
      f, [&](const CanFrame& g) { e.hrt_on_frame(g); }, 4, wire::kCommandCrcByte,
      wire::kCommandAliveByte, wire::kCommandFlagReserved);
  CanFrame bad;
  ASSERT_EQ(encode_command(2, cmd, &bad), EncodeResult::kOk);
  bad.id = command_id(3);  // a node the bench has not
  e.hrt_on_frame(bad);
  EXPECT_EQ(e.counters().rejected, 5u);
  expect_causes_add_up(e.counters());
}

// The printout's parentheses: opened by the first cause, closed by the next
// printed row or the end, an unprinted row in between changes nothing.
TEST(CounterLine, CausesInParentheses) {
  const CounterInfo rejected{"rejected", "rejected", CounterKind::kAnomaly, ""};
  const CounterInfo crc{"bad_crc", "crc", CounterKind::kCause, ""};
  const CounterInfo len{"bad_length", "len", CounterKind::kCause, ""};
  const CounterInfo quiet{"faults", nullptr, CounterKind::kAnomaly, ""};
  const CounterInfo late{"late", "late", CounterKind::kAnomaly, ""};
  CounterLine a;
  a.add(rejected, 3);
  a.add(crc, 1);
  a.add(len, 2);
  a.add(quiet, 9);
  a.add(late, 4);
  EXPECT_STREQ(a.c_str(), " rejected=3 (crc=1 len=2) late=4");
  CounterLine b;
  b.add(rejected, 3);
  b.add(crc, 1);
  b.add(quiet, 9);
  EXPECT_STREQ(b.c_str(), " rejected=3 (crc=1)");
  CounterLine c;
  c.add(crc, 1);
  c.add("faults", 7);
  EXPECT_STREQ(c.c_str(), " (crc=1) faults=7");
}

}  // namespace
}  // namespace mrm
