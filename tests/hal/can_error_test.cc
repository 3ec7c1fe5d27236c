// SPDX-License-Identifier: Apache-2.0
#include "hal/can_error.h"

#include <gtest/gtest.h>

namespace mrm {
namespace {

CanFrame error_frame(uint32_t classes, uint8_t crtl = 0) {
  CanFrame f;
  f.flags = CanFrame::kFlagError;
  f.id = classes;
  f.len = 8;
  f.data[1] = crtl;
  return f;
}

TEST(CanError, DecodesControllerStates) {
  const auto s = CanBusState::kErrorActive;
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrCrtl, kCanErrCrtlRxWarning), s),
            CanBusState::kErrorWarning);
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrCrtl, kCanErrCrtlTxPassive), s),
            CanBusState::kErrorPassive);
  // Passive wins over warning when a driver reports both.
  EXPECT_EQ(decode_error_frame_state(
                error_frame(kCanErrCrtl, kCanErrCrtlTxWarning | kCanErrCrtlRxPassive), s),
            CanBusState::kErrorPassive);
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrCrtl, kCanErrCrtlActive),
                                     CanBusState::kErrorPassive),
            CanBusState::kErrorActive);
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrBusOff), s), CanBusState::kBusOff);
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrRestarted), CanBusState::kBusOff),
            CanBusState::kErrorActive);
}

TEST(CanError, ReportsWithoutStateKeepTheState) {
  const auto s = CanBusState::kErrorWarning;
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrCrtl, kCanErrCrtlRxOverflow), s), s);
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrProt | kCanErrBusError), s), s);
  EXPECT_EQ(decode_error_frame_state(error_frame(kCanErrAck), s), s);
  CanFrame data;  // not an error frame at all
  data.id = kCanErrBusOff;
  EXPECT_EQ(decode_error_frame_state(data, s), s);
}

TEST(CanError, BusOffWinsOverEverything) {
  EXPECT_EQ(decode_error_frame_state(
                error_frame(kCanErrBusOff | kCanErrRestarted | kCanErrCrtl, kCanErrCrtlActive),
                CanBusState::kErrorActive),
            CanBusState::kBusOff);
}

TEST(CanError, MadeFramesDecodeToTheirState) {
  const CanBusState all[] = {CanBusState::kErrorActive, CanBusState::kErrorWarning,
                             CanBusState::kErrorPassive, CanBusState::kBusOff};
  for (CanBusState from : all) {
    for (CanBusState to : all) {
      const CanFrame f = make_state_error_frame(from, to);
      EXPECT_TRUE(f.flags & CanFrame::kFlagError);
      EXPECT_EQ(f.len, 8);
      EXPECT_EQ(decode_error_frame_state(f, from), to)
          << static_cast<int>(from) << " -> " << static_cast<int>(to);
    }
  }
  EXPECT_EQ(make_state_error_frame(CanBusState::kBusOff, CanBusState::kErrorActive).id,
            kCanErrRestarted);
}

}  // namespace
}  // namespace mrm
