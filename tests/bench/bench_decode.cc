// SPDX-License-Identifier: Apache-2.0
// Decode throughput of the codec: frames/s of classify + decode over the bus
// traffic of the 6-joint chain (per cycle one SYNC, six SENSOR and six
// COMMAND frames, a STATUS every 100 cycles; alive counters, cycles and
// values varying as on the bus, so every CRC differs), classic CAN and CAN
// FD, beside a baseline measured in the same run: the same frames through a
// loop that only copies each payload out (memcpy), the least any decode
// does. Printed: each rate and decode / baseline as a ratio of times per
// frame, which is what carries from one machine to another.
//   ./build/bench_decode [--benchmark_repetitions=5 ...]   (Google Benchmark flags)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "firmware/protocol/codec.h"

namespace mrm {
namespace {

constexpr int kJoints = 6;
constexpr int kCycles = 1000;

std::vector<CanFrame> BusTraffic(BusFormat fmt) {
  std::vector<CanFrame> v;
  uint8_t alive = 0;
  for (uint32_t k = 0; k < kCycles; ++k) {
    CanFrame f;
    encode_sync(SyncMsg{k}, &f, fmt);
    v.push_back(f);
    alive = static_cast<uint8_t>((alive + 1) & 0x0F);
    for (uint8_t j = 1; j <= kJoints; ++j) {
      SensorMsg s;
      s.position_rad = 1e-4 * k + 0.1 * j;
      s.joint_torque_nm = 1e-3 * (k % 7);
      s.cycle = static_cast<uint8_t>(k);
      s.alive = alive;
      encode_sensor(j, s, &f, fmt);
      v.push_back(f);
      CommandMsg c;
      c.motor_torque_nm = 0.01 * ((k + j) % 50);
      c.cycle = static_cast<uint8_t>(k);
      c.alive = alive;
      c.torque_enable = true;
      encode_command(j, c, &f, fmt);
      v.push_back(f);
      if (k % 100 == 0) {
        StatusMsg st;
        st.alive = alive;
        encode_status(j, st, &f, fmt);
        v.push_back(f);
      }
    }
  }
  return v;
}

// What the joint and the simulated amplifiers do with a frame: classify the
// id, decode the message it names (CRC, alive, fields).
bool Decode(const CanFrame& f, BusFormat fmt) {
  const FrameKind k = classify(f.id);
  switch (k.type) {
    case MessageType::kSync: {
      SyncMsg m;
      return decode_sync(f, &m, fmt) == DecodeResult::kOk;
    }
    case MessageType::kSensor: {
      SensorMsg m;
      const bool ok = decode_sensor(f, k.node, &m, fmt) == DecodeResult::kOk;
      benchmark::DoNotOptimize(m);
      return ok;
    }
    case MessageType::kCommand: {
      CommandMsg m;
      const bool ok = decode_command(f, k.node, &m, fmt) == DecodeResult::kOk;
      benchmark::DoNotOptimize(m);
      return ok;
    }
    case MessageType::kStatus: {
      StatusMsg m;
      return decode_status(f, k.node, &m, fmt) == DecodeResult::kOk;
    }
    default:
      return false;
  }
}

void BM_Decode(benchmark::State& state, BusFormat fmt) {
  const std::vector<CanFrame> frames = BusTraffic(fmt);
  int64_t ok = 0;
  for (auto _ : state) {
    for (const CanFrame& f : frames) ok += Decode(f, fmt) ? 1 : 0;
  }
  benchmark::DoNotOptimize(ok);
  if (ok != static_cast<int64_t>(frames.size()) * state.iterations())
    state.SkipWithError("a frame of the traffic did not decode");
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.size()));
}

// The baseline: each payload copied out, nothing checked.
void BM_MemcpyBaseline(benchmark::State& state, BusFormat fmt) {
  const std::vector<CanFrame> frames = BusTraffic(fmt);
  uint8_t out[64];
  for (auto _ : state) {
    for (const CanFrame& f : frames) {
      std::memcpy(out, f.data, f.len);
      benchmark::DoNotOptimize(out);
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(frames.size()));
}

BENCHMARK_CAPTURE(BM_MemcpyBaseline, classic, kClassic);
BENCHMARK_CAPTURE(BM_Decode, classic, kClassic);
BENCHMARK_CAPTURE(BM_MemcpyBaseline, fd, BusFormat::kFd);
BENCHMARK_CAPTURE(BM_Decode, fd, BusFormat::kFd);

// The console table, then the figures as rates and ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(OO_Tabular) {}  // no colour codes in a log
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const auto it = r.counters.find("items_per_second");
      std::string name = r.benchmark_name();  // "BM_Decode/fd", "..._median"
      const size_t m = name.rfind("_median");
      if (m != std::string::npos) name.resize(m);
      if (it != r.counters.end()) rate_[name] = it->second;
    }
  }
  void Print() const {
    for (const char* fmt : {"classic", "fd"}) {
      const auto d = rate_.find(std::string("BM_Decode/") + fmt);
      const auto b = rate_.find(std::string("BM_MemcpyBaseline/") + fmt);
      if (d == rate_.end() || b == rate_.end()) continue;
      std::printf(
          "decode %-7s: %.1f M frames/s; memcpy baseline %.1f M frames/s; "
          "decode / baseline = %.1fx the time per frame (rates per CPU second)\n",
          fmt, d->second / 1e6, b->second / 1e6, b->second / d->second);
    }
  }

 private:
  std::map<std::string, double> rate_;
};

}  // namespace
}  // namespace mrm

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  mrm::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.Print();
  benchmark::Shutdown();
  return 0;
}
