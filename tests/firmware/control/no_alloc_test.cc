// SPDX-License-Identifier: Apache-2.0
// Proves that a control step allocates nothing. The binary links the
// allocation interposer (tests/support/alloc_interposer.h): the C allocator
// (malloc, free, calloc, realloc, aligned_alloc, posix_memalign, memalign) and
// every replaceable operator new/delete (plain, array, nothrow, aligned,
// sized). Calls are counted only while an AllocScope is armed, i.e. inside the
// measured regions below; gtest's own allocations outside them do not count.
// Results are checked after disarming (a failing EXPECT allocates).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "firmware/control/adrc_controller.h"
#include "firmware/control/baseline_controller.h"
#include "firmware/control/controller_slot.h"
#include "firmware/control/trajectory.h"
#include "tests/support/alloc_interposer.h"

namespace mrm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

using test::AllocCounts;
using test::AllocScope;
using test::g_alloc_sink;

TEST(NoAllocInterposer, CountsNewInsideArmedRegion) {
  long news = 0;
  {
    AllocScope armed;
    g_alloc_sink = new int(3);
    armed.Disarm();
    news = armed.counts().new_delete;
  }
  EXPECT_GE(news, 1);
  delete static_cast<int*>(g_alloc_sink);
  g_alloc_sink = nullptr;
}

TEST(NoAllocInterposer, CountsEveryVariant) {
  long news = 0, cs = 0;
  {
    AllocScope armed;
    g_alloc_sink = new double[4];
    delete[] static_cast<double*>(g_alloc_sink);
    g_alloc_sink = new (std::nothrow) int(1);
    delete static_cast<int*>(g_alloc_sink);
    struct alignas(64) Wide {
      double d[8];
    };
    g_alloc_sink = new Wide;
    delete static_cast<Wide*>(g_alloc_sink);
    g_alloc_sink = std::malloc(16);
    g_alloc_sink = std::realloc(g_alloc_sink, 32);
    std::free(g_alloc_sink);
    g_alloc_sink = std::calloc(2, 8);
    std::free(g_alloc_sink);
    g_alloc_sink = std::aligned_alloc(64, 128);
    std::free(g_alloc_sink);
    void* p = nullptr;
    if (posix_memalign(&p, 64, 64) == 0) g_alloc_sink = p;
    std::free(p);
    armed.Disarm();
    const AllocCounts n = armed.counts();
    news = n.new_delete;
    cs = n.c_alloc;
  }
  EXPECT_EQ(news, 6);  // 3 news, 3 deletes
  EXPECT_EQ(cs, 9);    // malloc realloc free calloc free aligned_alloc free posix_memalign free
  g_alloc_sink = nullptr;
}

TEST(NoAllocInterposer, DisarmedCallsAreNotCounted) {
  AllocScope armed;
  armed.Disarm();
  g_alloc_sink = new int(4);
  delete static_cast<int*>(g_alloc_sink);
  g_alloc_sink = std::malloc(8);
  std::free(g_alloc_sink);
  const AllocCounts n = armed.counts();
  EXPECT_EQ(n.new_delete, 0);
  EXPECT_EQ(n.c_alloc, 0);
}

// A joint following the paper's trajectory with a rough sinusoidal tracking
// error and sensed torque; every ~1000th step pushes the torque into saturation
// and one late step is a NaN measurement, so every branch of step() runs.
struct Drive {
  double sum_tau = 0.0;
  int non_finite = 0;
  int saturated = 0;
};

Drive RunSteps(JointController& c, const SineTrajectory& traj, int steps) {
  Drive d;
  c.reset({0.0, 0.0}, traj.evaluate(0.0));
  for (int k = 1; k <= steps; ++k) {
    const double t = k * 1e-3;
    const JointReference r = traj.evaluate(t);
    JointMeasurement m{r.q + 2e-4 * std::sin(7.0 * t), 0.3 * std::sin(2.0 * t)};
    if (k % 1000 == 500) m.tau_sensor_nm = 100.0 * ((k / 1000) % 2 ? 1.0 : -1.0);
    // One NaN sample: rejected without touching any state (controller_test.cc,
    // RecoverAfterOneNanEncoderSample).
    if (k == steps - 100) m.q_rad = std::nan("");
    // Lost samples now and then: the law coasts over them (every kind's hrt_coast()).
    if (k % 300 == 7) {  // periods k, k+1, k+2 without a sample
      c.hrt_coast(3);
      k += 2;
      continue;
    }
    const ControlOutput o = c.hrt_step(m, r);
    d.sum_tau += o.tau_applied_nm;
    if (!o.finite) ++d.non_finite;
    if (o.saturation_dir != 0) ++d.saturated;
  }
  return d;
}

SineTrajectory PaperTrajectory() {
  const SineTerm terms[2] = {{0.3, kPi / 20.0, 0.0}, {kPi / 18.0, kPi / 10.0, 0.0}};
  SineTrajectory t;
  t.set(terms, 2, 1.0);
  return t;
}

// Runs f with the allocation counter armed and expects it to allocate nothing
// (operator new/delete and the C allocator alike).
template <class F>
void ExpectNoAllocation(F&& f) {
  AllocScope armed;
  f();
  armed.Disarm();
  const AllocCounts n = armed.counts();
  EXPECT_EQ(n.new_delete, 0);
  EXPECT_EQ(n.c_alloc, 0);
}

TEST(NoAlloc, ControlStepOfEveryKind) {
  const JointControlParams p;
  const SineTrajectory traj = PaperTrajectory();
  AdrcController adrc(p);
  BaselineController sgn(p, false), sat(p, true);
  JointController* kinds[3] = {&adrc, &sgn, &sat};
  Drive drive[3];
  ExpectNoAllocation([&] {
    for (int i = 0; i < 3; ++i) drive[i] = RunSteps(*kinds[i], traj, 12000);
  });
  for (const Drive& d : drive) {
    EXPECT_TRUE(std::isfinite(d.sum_tau));
    EXPECT_GE(d.non_finite, 1);  // the NaN step ran (and, see controller_test, more)
    EXPECT_GE(d.saturated, 10);  // the saturation branch ran
  }
}

TEST(NoAlloc, ControllerSlotConstructionAndSteps) {
  const JointControlParams p;
  const SineTrajectory traj = PaperTrajectory();
  Drive d;
  ExpectNoAllocation([&] {
    ControllerSlot slot(p, ControllerKind::kAdrc);
    d = RunSteps(slot.get(), traj, 10000);
  });
  EXPECT_TRUE(std::isfinite(d.sum_tau));
}

TEST(NoAlloc, TrajectoryEvaluate) {
  const SineTrajectory traj = PaperTrajectory();
  double sum = 0.0;
  ExpectNoAllocation([&] {
    for (int k = 0; k < 20000; ++k) {
      const JointReference r = traj.evaluate(k * 1e-3);
      sum += r.q + r.qd + r.qdd;
    }
  });
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace mrm::control
