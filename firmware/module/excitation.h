// SPDX-License-Identifier: Apache-2.0
// The identification excitation of one joint as a function of time, the same
// plan on every joint of the arm (each knows its index and the arm's size, so
// the joints stay decentralized and still take turns):
//   1. constant-velocity sweeps, all joints together, at log-spaced
//      velocities: 0 -> +D -> -D -> 0 at each (the Stribeck curve, both ways
//      over the same angles),
//   2. per posture (0, then +-span/2 on every joint), each joint in turn a
//      multi-sine around the posture while the others hold it (the inertia
//      the motor sees, and how it varies with the other joints' angles).
// Angles are relative to the joint's angle at entry. HARD-REAL-TIME
// (reference): closed form over a fixed-size plan, no heap.
#pragma once

#include "firmware/module/identification_params.h"

namespace mrm::module {

struct ExcitationReference {
  double q = 0.0, qd = 0.0, qdd = 0.0;  // relative to the entry angle
};

class Excitation {
 public:
  // joint: 0-based index in an arm of `joints`.
  void plan(const IdentificationParams& p, int joint, int joints) noexcept;
  ExcitationReference reference(double t) const noexcept;
  double duration_s() const noexcept { return duration_; }
  double sweeps_end_s() const noexcept { return sweeps_end_; }  // the multi-sines start

 private:
  enum class Kind : unsigned char { kMove, kHold, kMultisine };
  struct Segment {
    Kind kind = Kind::kHold;
    double t0 = 0.0, length = 0.0;
    double from = 0.0, to = 0.0, speed = 0.0;  // kMove; kHold, kMultisine: from
  };
  static constexpr int kMaxSegments = 16 * 4 + 3 * (2 + 16) + 4;
  void add(Kind kind, double from, double to, double speed, double length) noexcept;
  void move(double from, double to, double speed) noexcept;
  ExcitationReference move_at(const Segment& s, double t) const noexcept;
  ExcitationReference multisine_at(const Segment& s, double t) const noexcept;

  Segment seg_[kMaxSegments];
  int count_ = 0;
  double duration_ = 0.0, accel_ = 1.0, sweeps_end_ = 0.0;
  double ms_amp_[4] = {}, ms_omega_[4] = {}, ms_phase_[4] = {};
};

}  // namespace mrm::module
