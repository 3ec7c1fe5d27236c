// SPDX-License-Identifier: Apache-2.0
// Producer and consumer on two threads, as in the programs: every item
// arrives once, in order, and what the logger threads write is what was
// pushed. Sizes are chosen so the rings fill up and wrap many times.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "firmware/util/spsc_ring.h"
#include "runtime/telemetry.h"
#include "sim_bus/csv_writer.h"
#include "tests/support/temp_path.h"

namespace mrm {
namespace {

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

struct Item {
  uint64_t seq;
  double payload[3];
};

TEST(SpscRing, EveryItemArrivesOnceInOrderAcrossThreads) {
  constexpr uint64_t kItems = 200000;
  auto ring = std::make_unique<SpscRing<Item, 256>>();
  uint64_t pushed = 0;
  std::thread producer([&] {
    for (uint64_t i = 0; i < kItems; ++i) {
      Item it{i, {double(i), -double(i), 0.5 * double(i)}};
      while (!ring->hrt_push(it)) std::this_thread::yield();
      ++pushed;
    }
  });
  uint64_t next = 0;
  bool ordered = true, intact = true;
  while (next < kItems) {
    Item it;
    if (!ring->hrt_pop(&it)) {
      std::this_thread::yield();
      continue;
    }
    ordered = ordered && it.seq == next;
    intact = intact && it.payload[0] == double(it.seq) && it.payload[1] == -double(it.seq) &&
             it.payload[2] == 0.5 * double(it.seq);
    ++next;
  }
  producer.join();
  Item extra;
  EXPECT_FALSE(ring->hrt_pop(&extra));
  EXPECT_TRUE(ordered);
  EXPECT_TRUE(intact);
  EXPECT_EQ(pushed, kItems);
  // Every failed push above was counted as a drop (the producer retried them).
  EXPECT_GT(ring->dropped(), 0u);
}

TEST(TelemetryLogger, WritesEveryPushedSampleOrCountsItDropped) {
  const std::string path = mrm::test::TempPath("threads_telemetry", ".csv");
  std::remove(path.c_str());
  runtime::TelemetryLogger logger;
  std::string error;
  ASSERT_TRUE(logger.start(path, &error)) << error;
  constexpr uint32_t kSamples = 100000;  // > the ring's 16384: it fills and drops
  std::thread loop([&] {
    for (uint32_t k = 0; k < kSamples; ++k) {
      runtime::TelemetrySample s{};
      s.cycle = k;
      s.t = 1e-3 * k;
      s.loop_cycle = k;
      logger.hrt_push(s);
    }
  });
  loop.join();
  ASSERT_TRUE(logger.stop(&error)) << error;
  EXPECT_EQ(logger.written() + logger.dropped(), kSamples);
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 1 + logger.written());
  // Rows keep the loop's order (drops leave gaps, never reorder).
  long last = -1;
  for (size_t i = 1; i < lines.size(); ++i) {
    const long cycle = std::stol(lines[i].substr(0, lines[i].find(',')));
    ASSERT_GT(cycle, last) << "row " << i;
    last = cycle;
  }
  std::remove(path.c_str());
}

constexpr int kJoints = sim::kMaxJoints;  // widest rows: the writer's buffer fills fastest

sim::CycleRecord Record(int k) {
  sim::CycleRecord r;
  r.t = 1e-3 * k;
  r.n = kJoints;
  for (int j = 0; j < kJoints; ++j) r.joint[j].q = k + 0.125 * j;
  return r;
}

TEST(CsvWriter, WritesEveryRecordFromTheSimulationThread) {
  const std::string path = mrm::test::TempPath("threads_run", ".csv");
  std::remove(path.c_str());
  constexpr int kRecords = 30000;  // > the ring's 4096 and many 128 KiB buffers
  sim::CsvWriter w;
  std::string error;
  ASSERT_TRUE(w.open(path, kJoints, &error)) << error;
  std::thread simulation([&] {
    for (int k = 0; k < kRecords; ++k) {
      w.hrt_write(Record(k));
    }
  });
  simulation.join();
  ASSERT_TRUE(w.close(&error)) << error;
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), static_cast<size_t>(1 + kRecords));
  EXPECT_EQ(lines[0] + "\n", sim::CsvWriter::header(kJoints));
  for (int k = 0; k < kRecords; k += 997) {
    std::vector<char> row(sim::CsvWriter::row_capacity(kJoints));
    char* end = sim::CsvWriter::format_row(Record(k), row.data());
    EXPECT_EQ(lines[1 + k] + "\n", std::string(row.data(), end)) << "record " << k;
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace mrm
