// Proves that a control step allocates nothing. The binary interposes the C
// allocator (malloc, free, calloc, realloc, aligned_alloc, posix_memalign,
// memalign) and every replaceable operator new/delete (plain, array, nothrow,
// aligned, sized). Calls are counted only while g_armed is set, i.e. inside
// the measured regions below; gtest's own allocations outside them do not
// count. Results are checked after disarming (a failing EXPECT allocates).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "firmware/control/adrc_controller.h"
#include "firmware/control/baseline_controller.h"
#include "firmware/control/controller_slot.h"
#include "firmware/control/trajectory.h"

// ---------------------------------------------------------------------------
// The interposer.

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_c_calls{0};    // malloc family, free included
std::atomic<long> g_new_calls{0};  // operator new/delete, every variant
void* volatile g_sink = nullptr;   // defeats new/delete pair elision

inline void CountC() {
  if (g_armed.load(std::memory_order_relaxed)) g_c_calls.fetch_add(1, std::memory_order_relaxed);
}
inline void CountNew() {
  if (g_armed.load(std::memory_order_relaxed)) {
    g_new_calls.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace

extern "C" {
// glibc's real allocator, exported under these names.
void* __libc_malloc(size_t n);
void __libc_free(void* p);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t n);
void* __libc_memalign(size_t alignment, size_t n);

void* malloc(size_t n) noexcept {
  CountC();
  return __libc_malloc(n);
}
void free(void* p) noexcept {
  CountC();
  __libc_free(p);
}
void* calloc(size_t n, size_t size) noexcept {
  CountC();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) noexcept {
  CountC();
  return __libc_realloc(p, n);
}
void* aligned_alloc(size_t alignment, size_t n) noexcept {
  CountC();
  return __libc_memalign(alignment, n);
}
void* memalign(size_t alignment, size_t n) noexcept {
  CountC();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) noexcept {
  CountC();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
void* NewImpl(size_t n) {
  CountNew();
  void* p = __libc_malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* NewAlignedImpl(size_t n, std::align_val_t a) {
  CountNew();
  void* p = __libc_memalign(static_cast<size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* NewNothrowImpl(size_t n) noexcept {
  CountNew();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* NewAlignedNothrowImpl(size_t n, std::align_val_t a) noexcept {
  CountNew();
  return __libc_memalign(static_cast<size_t>(a), n == 0 ? 1 : n);
}
void DeleteImpl(void* p) noexcept {
  CountNew();
  __libc_free(p);
}
}  // namespace

void* operator new(size_t n) { return NewImpl(n); }
void* operator new[](size_t n) { return NewImpl(n); }
void* operator new(size_t n, const std::nothrow_t&) noexcept { return NewNothrowImpl(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return NewNothrowImpl(n); }
void* operator new(size_t n, std::align_val_t a) { return NewAlignedImpl(n, a); }
void* operator new[](size_t n, std::align_val_t a) { return NewAlignedImpl(n, a); }
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return NewAlignedNothrowImpl(n, a);
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return NewAlignedNothrowImpl(n, a);
}
void operator delete(void* p) noexcept { DeleteImpl(p); }
void operator delete[](void* p) noexcept { DeleteImpl(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { DeleteImpl(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { DeleteImpl(p); }
void operator delete(void* p, size_t) noexcept { DeleteImpl(p); }
void operator delete[](void* p, size_t) noexcept { DeleteImpl(p); }
void operator delete(void* p, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete[](void* p, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { DeleteImpl(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { DeleteImpl(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { DeleteImpl(p); }

// ---------------------------------------------------------------------------

namespace mrm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Arms the counters for its lifetime and reports what was counted.
class ArmedRegion {
 public:
  ArmedRegion() {
    g_c_calls.store(0);
    g_new_calls.store(0);
    g_armed.store(true, std::memory_order_seq_cst);
  }
  ~ArmedRegion() { Disarm(); }
  void Disarm() { g_armed.store(false, std::memory_order_seq_cst); }
  static long c_calls() { return g_c_calls.load(); }
  static long new_calls() { return g_new_calls.load(); }
};

TEST(NoAllocInterposer, CountsNewInsideArmedRegion) {
  {
    ArmedRegion armed;
    g_sink = new int(3);
    armed.Disarm();
  }
  EXPECT_GE(ArmedRegion::new_calls(), 1);
  delete static_cast<int*>(g_sink);
  g_sink = nullptr;
}

TEST(NoAllocInterposer, CountsEveryVariant) {
  long news = 0, cs = 0;
  {
    ArmedRegion armed;
    g_sink = new double[4];
    delete[] static_cast<double*>(g_sink);
    g_sink = new (std::nothrow) int(1);
    delete static_cast<int*>(g_sink);
    struct alignas(64) Wide {
      double d[8];
    };
    g_sink = new Wide;
    delete static_cast<Wide*>(g_sink);
    g_sink = std::malloc(16);
    g_sink = std::realloc(g_sink, 32);
    std::free(g_sink);
    g_sink = std::calloc(2, 8);
    std::free(g_sink);
    g_sink = std::aligned_alloc(64, 128);
    std::free(g_sink);
    void* p = nullptr;
    if (posix_memalign(&p, 64, 64) == 0) g_sink = p;
    std::free(p);
    armed.Disarm();
    news = ArmedRegion::new_calls();
    cs = ArmedRegion::c_calls();
  }
  EXPECT_EQ(news, 6);  // 3 news, 3 deletes
  EXPECT_EQ(cs, 9);    // malloc realloc free calloc free aligned_alloc free posix_memalign free
  g_sink = nullptr;
}

TEST(NoAllocInterposer, DisarmedCallsAreNotCounted) {
  ArmedRegion armed;
  armed.Disarm();
  g_sink = new int(4);
  delete static_cast<int*>(g_sink);
  g_sink = std::malloc(8);
  std::free(g_sink);
  EXPECT_EQ(ArmedRegion::new_calls(), 0);
  EXPECT_EQ(ArmedRegion::c_calls(), 0);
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
    const ControlOutput o = c.step(m, r);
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

TEST(NoAlloc, ControlStepOfEveryKind) {
  const JointControlParams p;
  const SineTrajectory traj = PaperTrajectory();
  AdrcController adrc(p);
  BaselineController sgn(p, false), sat(p, true);
  JointController* kinds[3] = {&adrc, &sgn, &sat};
  Drive drive[3];
  long news = -1, cs = -1;
  {
    ArmedRegion armed;
    for (int i = 0; i < 3; ++i) drive[i] = RunSteps(*kinds[i], traj, 12000);
    armed.Disarm();
    news = ArmedRegion::new_calls();
    cs = ArmedRegion::c_calls();
  }
  EXPECT_EQ(news, 0);
  EXPECT_EQ(cs, 0);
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
  long news = -1, cs = -1;
  {
    ArmedRegion armed;
    ControllerSlot slot(p, ControllerKind::kAdrc);
    d = RunSteps(slot.get(), traj, 10000);
    armed.Disarm();
    news = ArmedRegion::new_calls();
    cs = ArmedRegion::c_calls();
  }
  EXPECT_EQ(news, 0);
  EXPECT_EQ(cs, 0);
  EXPECT_TRUE(std::isfinite(d.sum_tau));
}

TEST(NoAlloc, TrajectoryEvaluate) {
  const SineTrajectory traj = PaperTrajectory();
  double sum = 0.0;
  long news = -1, cs = -1;
  {
    ArmedRegion armed;
    for (int k = 0; k < 20000; ++k) {
      const JointReference r = traj.evaluate(k * 1e-3);
      sum += r.q + r.qd + r.qdd;
    }
    armed.Disarm();
    news = ArmedRegion::new_calls();
    cs = ArmedRegion::c_calls();
  }
  EXPECT_EQ(news, 0);
  EXPECT_EQ(cs, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace mrm::control
