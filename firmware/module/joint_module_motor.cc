// SPDX-License-Identifier: Apache-2.0
// The MOTOR frame: the motor encoder of a module that has one. It joins the
// SENSOR sample of the same cycle (take_sample); a refused or late one is
// counted and the law goes on without it (elastic_sensing.h reconstructs the
// rotor from the link encoder and the torque). The SENSOR frame alone is
// supervised (sensor_supervision.h): it is the sample.
#include "firmware/module/joint_module.h"

namespace mrm::module {

void JointModule::on_motor(const CanFrame& f) noexcept {
  MotorMsg m;
  if (const DecodeResult r = decode_motor(f, cfg_.node, &m, cfg_.format); r != DecodeResult::kOk) {
    count_refused(r, &counters_.bad_crc, &counters_.bad_length, &counters_.bad_field);
    ++counters_.rejected_frames;
    return;
  }
  if (refuses(motor_alive_.check(m.alive))) {
    ++counters_.rejected_frames;
    ++counters_.stale;
    return;
  }
  if (!synced_ || m.cycle != cycle_byte(sync_cycle_) || stepped_) {
    ++counters_.late;  // valid but not for the cycle that is open
    return;
  }
  motor_theta_ = m.theta_rad;
  motor_cycle_ = sync_cycle_;
  have_motor_ = true;
}

}  // namespace mrm::module
