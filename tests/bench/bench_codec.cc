// SPDX-License-Identifier: Apache-2.0
// Encode + decode of one sensor frame (the per-cycle hot path of a joint).
// Run: ./build/bench_codec
#include <benchmark/benchmark.h>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"

namespace mrm {
namespace {

void BM_SensorEncodeDecode(benchmark::State& state) {
  SensorMsg in;
  in.joint_torque_nm = 1.5;
  SensorMsg out;
  CanFrame f;
  uint8_t alive = 0;
  for (auto _ : state) {
    in.position_rad += 1e-4;
    in.alive = alive = static_cast<uint8_t>((alive + 1) & 0x0F);
    benchmark::DoNotOptimize(encode_sensor(3, in, &f));
    benchmark::DoNotOptimize(decode_sensor(f, 3, &out));
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_SensorEncodeDecode);

void BM_Crc8H2F_8Bytes(benchmark::State& state) {
  uint8_t data[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  for (auto _ : state) {
    data[0]++;
    benchmark::DoNotOptimize(e2e_crc(0x181, data, 7));
  }
}
BENCHMARK(BM_Crc8H2F_8Bytes);

}  // namespace
}  // namespace mrm
