// SPDX-License-Identifier: Apache-2.0
// Rates of mrm-trace's parse + decode and analyze (target: >= 1 M frames/s).
//   ./build/bench_trace          (items_per_second = frames/s)
// The input is a 20 s in-process bench trace (~100 000 frames) in memory.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <string>

#include "bench_config/bench_loader.h"
#include "tests/support/temp_dir.h"
#include "trace/analyze.h"
#include "trace/frame_decoder.h"
#include "trace/synth.h"
#include "trace/trace_input.h"

namespace {

struct Fixture {
  mrm::sim::BenchConfig bench;
  mrm::dbc::ParseResult db;
  std::string text;
  size_t frames = 0;
  Fixture() {
    std::string error;
    if (!mrm::config::load_bench(MRM_DEFAULT_CONFIG, &bench, &error)) std::abort();
    db = mrm::dbc::parse_file(MRM_DEFAULT_DBC);
    mrm::trace::SynthSpec s;
    s.bench = &bench;
    s.situation = &bench.situations.at("fusion");
    s.duration_s = 20.0;
    const std::string path =
        mrm::test::TempDir() + "/bench_trace_" + std::to_string(getpid()) + ".log";
    if (!mrm::trace::synth_trace(s, path, &error) || !mrm::trace::read_input(path, &text, &error)) {
      std::abort();
    }
    std::remove(path.c_str());
    frames = mrm::trace::walk(text, [](const mrm::candump::Entry&, std::string_view) {}).frames;
  }
};

const Fixture& fx() {
  static const Fixture f;
  return f;
}

void BM_Parse(benchmark::State& state) {
  const Fixture& f = fx();
  for (auto _ : state) {
    uint64_t sum = 0;
    mrm::trace::walk(f.text,
                     [&](const mrm::candump::Entry& e, std::string_view) { sum += e.frame.id; });
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.frames));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * f.text.size()));
}
BENCHMARK(BM_Parse)->Unit(benchmark::kMillisecond);

void BM_Decode(benchmark::State& state) {  // mrm-trace decode --quiet: codec + E2E + DBC check
  const Fixture& f = fx();
  for (auto _ : state) {
    mrm::trace::FrameDecoder dec(&f.db.db);
    mrm::trace::walk(f.text, [&](const mrm::candump::Entry& e, std::string_view) {
      benchmark::DoNotOptimize(dec.decode(e.frame, nullptr, 0));
    });
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.frames));
}
BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond);

void BM_DecodeText(benchmark::State& state) {  // with the per-frame text (printing excluded)
  const Fixture& f = fx();
  char buf[512];
  for (auto _ : state) {
    mrm::trace::FrameDecoder dec(&f.db.db);
    mrm::trace::walk(f.text, [&](const mrm::candump::Entry& e, std::string_view) {
      benchmark::DoNotOptimize(dec.decode(e.frame, buf, sizeof buf));
    });
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.frames));
}
BENCHMARK(BM_DecodeText)->Unit(benchmark::kMillisecond);

void BM_Analyze(benchmark::State& state) {
  const Fixture& f = fx();
  mrm::trace::AnalyzeSpec spec;
  spec.bench = &f.bench;
  spec.situation = &f.bench.situations.at("fusion");
  for (auto _ : state) benchmark::DoNotOptimize(mrm::trace::analyze(f.text, spec).cycles);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * f.frames));
}
BENCHMARK(BM_Analyze)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
