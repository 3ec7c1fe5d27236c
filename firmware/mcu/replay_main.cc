// SPDX-License-Identifier: Apache-2.0
// The Cortex-M7 replay image (QEMU mps2-an500, semihosting): every recorded
// joint of the golden traces (replay_vectors.h) through the joint module
// firmware, every COMMAND compared bit for bit (replay.h). Exit 0 only when
// no frame differs. Also measures, per control cycle, the instructions spent
// in the module (SysTick under QEMU -icount, calibrated against a loop of
// known length), the instructions an authenticated bus adds to a joint's
// cycle (firmware/auth: the SYNC and SENSOR checked, the COMMAND signed),
// and the deepest stack the replay reached (painted stack).
//   command line (QEMU -append): mutate=RUN:INDEX flips a bit of that run's
//   recorded COMMAND number INDEX (0-based): the image must then fail.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <new>

#include "firmware/auth/session.h"
#include "firmware/mcu/replay.h"
#include "firmware/mcu/replay_vectors.h"
#include "firmware/mcu/semihosting.h"

extern "C" uint32_t __stack_bottom, __stack_top;

namespace mrm::mcu {
namespace {

volatile uint32_t* const kSystCsr = reinterpret_cast<volatile uint32_t*>(0xE000E010);
volatile uint32_t* const kSystRvr = reinterpret_cast<volatile uint32_t*>(0xE000E014);
volatile uint32_t* const kSystCvr = reinterpret_cast<volatile uint32_t*>(0xE000E018);

// SysTick (24-bit, counting down at the core clock) as a 32-bit up-counter;
// correct while two reads are less than 2^24 ticks apart.
uint32_t g_last = 0, g_ticks = 0;
uint32_t ticks() {
  const uint32_t cur = *kSystCvr;
  g_ticks += (g_last - cur) & 0xFFFFFF;
  g_last = cur;
  return g_ticks;
}

void start_systick() {
  *kSystRvr = 0xFFFFFF;
  *kSystCvr = 0;
  *kSystCsr = 5;  // enable, core clock, no interrupt
  g_last = *kSystCvr;
}

// Ticks for 2 * n instructions (subs + bne per turn).
uint32_t calibrate(uint32_t n) {
  const uint32_t t0 = ticks();
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(n)
      :
      : "cc");
  return ticks() - t0;
}

// Paints the unused part of the stack below the current frame; the deepest
// word no longer holding the paint shows the most the stack was used.
constexpr uint32_t kPaint = 0xC0FFEE11;
void paint_stack() {
  uintptr_t sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  const uintptr_t stop = sp - 256;  // leave this function's own frame alone
  for (uint32_t* p = &__stack_bottom; reinterpret_cast<uintptr_t>(p) < stop; ++p) *p = kPaint;
}
uint32_t stack_used_bytes() {
  const uint32_t* p = &__stack_bottom;
  while (p < &__stack_top && *p == kPaint) ++p;
  return static_cast<uint32_t>(reinterpret_cast<uintptr_t>(&__stack_top) -
                               reinterpret_cast<uintptr_t>(p));
}

// "mutate=R:I" in the command line.
bool parse_mutation(const char* cmd, int32_t* run, int32_t* index) {
  const char* m = std::strstr(cmd, "mutate=");
  if (!m) return false;
  m += 7;
  int32_t v[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    if (*m < '0' || *m > '9') return false;
    while (*m >= '0' && *m <= '9') v[k] = v[k] * 10 + (*m++ - '0');
    if (k == 0 && *m++ != ':') return false;
  }
  *run = v[0];
  *index = v[1];
  return true;
}

constexpr uint32_t kMaxCycles = 4096;
uint32_t g_cycle_ticks[kMaxCycles];
module::JointModuleConfig g_cfg;

}  // namespace
}  // namespace mrm::mcu

namespace mrm::mcu {
namespace {

// The authenticated joint-cycle's extra work, as the joint does it
// (auth::Session): SYNC and SENSOR of cycle k checked, COMMAND of k signed;
// the frames are signed beforehand, outside the count. Static storage, set
// up once: no heap, and nothing on the painted stack but the frames.
constexpr uint32_t kAuthCycles = 1000;
alignas(auth::Session) unsigned char g_session[sizeof(auth::Session)];
alignas(auth::Cmac) unsigned char g_sender[2][sizeof(auth::Cmac)];

// noinline: its frames must not deepen mcu_main's frame under the replay.
__attribute__((noinline)) uint32_t auth_cycle_ticks(uint32_t* failures) {
  auth::Keys keys;
  for (size_t i = 0; i < auth::kKeyBytes; ++i) {
    keys.master[i] = static_cast<uint8_t>(i + 1);
    keys.node[i] = static_cast<uint8_t>(3 * i + 7);
  }
  auto* session = ::new (g_session) auth::Session;
  auto* master = ::new (g_sender[0]) auth::Cmac;
  auto* node = ::new (g_sender[1]) auth::Cmac;
  session->configure(&keys, 1);
  if (!master->set_key(keys.master) || !node->set_key(keys.node)) return 0;
  uint32_t total = 0;
  for (uint32_t k = 1; k <= kAuthCycles; ++k) {
    CanFrame sync, sensor, command, plain;
    encode_sync({k}, &sync, BusFormat::kFd);
    auth::hrt_protect(&sync, *master, {1, k});
    SensorMsg sm;
    sm.cycle = cycle_byte(k);
    sm.alive = static_cast<uint8_t>(k % 16);
    encode_sensor(1, sm, &sensor, BusFormat::kFd);
    auth::hrt_protect(&sensor, *node, {1, k});
    CommandMsg cm;
    cm.cycle = cycle_byte(k);
    encode_command(1, cm, &command, BusFormat::kFd);
    const uint32_t t0 = ticks();
    const bool ok = session->hrt_accept_sync(sync, &plain) &&
                    session->hrt_accept_cycle_frame(sensor, k, &plain) &&
                    session->hrt_protect(&command, k);
    total += ticks() - t0;
    if (!ok) ++*failures;
  }
  return total;
}

}  // namespace
}  // namespace mrm::mcu

extern "C" int mcu_main() {
  using namespace mrm::mcu;
  Line out;
  char cmd[128] = {};
  int32_t mutate_run = -1, mutate_index = -1;
  if (sh_cmdline(cmd, sizeof cmd) && std::strstr(cmd, "mutate=") &&
      !parse_mutation(cmd, &mutate_run, &mutate_index)) {
    out.s("mcu-replay: bad command line '").s(cmd).s("': expected mutate=RUN:INDEX").put();
    return 1;
  }
  start_systick();
  constexpr uint32_t kCalTurns = 1000000;
  const uint32_t cal_ticks = calibrate(kCalTurns);
  const uint64_t cal_instr = 2ull * kCalTurns;
  out.s("mcu-replay: calibration ")
      .u(cal_instr)
      .s(" instructions in ")
      .u(cal_ticks)
      .s(" SysTick ticks")
      .put();
  if (kReplayRunCount == 0) {
    out.s("mcu-replay: no recorded runs in this image (built with no_vectors.cc)").put();
    return 0;
  }
  paint_stack();
  uint64_t total_recorded = 0, total_differing = 0, worst_cycle = 0, all_ticks = 0, all_cycles = 0;
  bool ok = true;
  for (uint32_t k = 0; k < kReplayRunCount; ++k) {
    const ReplayRun& run = kReplayRuns[k];
    mrm::control::ParamCheck check;
    const ConfigError ce = make_config(run.config, &g_cfg, &check);
    if (ce != ConfigError::kNone) {
      out.s("mcu-replay: run ").u(k).s(" ").s(run.trace).s(": ").s(to_string(ce));
      if (ce == ConfigError::kParams) out.s(": ").s(check.what).s(" ").s(check.requirement);
      out.put();
      ok = false;
      continue;
    }
    ReplayTiming timing;
    timing.ticks = ticks;
    timing.cycle_ticks = g_cycle_ticks;
    timing.capacity = kMaxCycles;
    const ReplayResult r =
        replay(run, g_cfg, static_cast<int32_t>(k) == mutate_run ? mutate_index : -1, &timing);
    // Instructions per cycle: median and maximum of the cycles' tick sums.
    std::sort(g_cycle_ticks, g_cycle_ticks + timing.cycles);
    const uint64_t med = timing.cycles ? g_cycle_ticks[timing.cycles / 2] : 0;
    const uint64_t max = timing.cycles ? g_cycle_ticks[timing.cycles - 1] : 0;
    for (uint32_t c = 0; c < timing.cycles; ++c) all_ticks += g_cycle_ticks[c];
    all_cycles += timing.cycles;
    worst_cycle = std::max(worst_cycle, max);
    out.s("run ")
        .u(k)
        .s(" ")
        .s(run.trace)
        .s(" joint ")
        .u(run.config.node)
        .s(" ")
        .s(run.controller)
        .s(": ")
        .u(r.recorded)
        .s(" recorded, ")
        .u(r.produced)
        .s(" produced, ")
        .u(r.differing)
        .s(" differing COMMAND frames; ")
        .u(timing.cycles)
        .s(" cycles, instructions per cycle median ")
        .u(med * cal_instr / cal_ticks)
        .s(" max ")
        .u(max * cal_instr / cal_ticks)
        .put();
    if (r.differing) {
      out.s("  first difference: COMMAND #")
          .i(r.first_diff)
          .s(" recorded ")
          .hex(r.first_recorded, r.first_recorded_len)
          .s(" produced ")
          .hex(r.first_produced, r.first_produced_len)
          .put();
    }
    if (!r.well_formed || r.recorded == 0) {
      out.s("  the run's tables are malformed or empty").put();
      ok = false;
    }
    total_recorded += r.recorded;
    total_differing += r.differing;
  }
  out.s("mcu-replay: ")
      .u(kReplayRunCount)
      .s(" runs, ")
      .u(total_recorded)
      .s(" recorded COMMAND frames, ")
      .u(total_differing)
      .s(" differing")
      .put();
  out.s("mcu-replay: instructions per control cycle, mean ")
      .u(all_cycles ? all_ticks * cal_instr / cal_ticks / all_cycles : 0)
      .s(", worst ")
      .u(worst_cycle * cal_instr / cal_ticks)
      .s(" (resolution ")
      .u(cal_instr / cal_ticks)
      .s(" per tick and module call)")
      .put();
  out.s("mcu-replay: deepest stack ")
      .u(stack_used_bytes())
      .s(" bytes (painted, whole image)")
      .put();
  // After the painted figure: the measurement's own frames are not the joint's.
  uint32_t auth_failures = 0;
  const uint64_t auth_ticks = auth_cycle_ticks(&auth_failures);
  out.s("mcu-replay: authenticated bus, instructions per joint-cycle (SYNC + SENSOR checked, "
        "COMMAND signed), mean of ")
      .u(kAuthCycles)
      .s(": ")
      .u(auth_ticks * cal_instr / cal_ticks / kAuthCycles)
      .s(", failures ")
      .u(auth_failures)
      .put();
  ok = ok && auth_failures == 0 && auth_ticks > 0;
  return ok && total_differing == 0 ? 0 : 1;
}
