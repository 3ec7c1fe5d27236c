// SPDX-License-Identifier: Apache-2.0
// SocketCanPort::open() on whatever kernel runs the tests: without AF_CAN it must fail
// with the errno-97 message that points at tools/with-vcan; with AF_CAN it must report a
// missing interface clearly, and where vcan0 is up it must carry a frame.
#include <errno.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include "hal/socketcan_port.h"

namespace mrm {
namespace {

bool kernel_has_can() {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return false;
  close(fd);
  return true;
}

TEST(SocketCanOpen, RejectsBadInterfaceNamesOnAnyKernel) {
  std::string error;
  EXPECT_EQ(SocketCanPort::open("", {}, &error), nullptr);
  EXPECT_NE(error.find("invalid CAN interface name"), std::string::npos) << error;
  EXPECT_EQ(SocketCanPort::open("a-name-longer-than-ifnamsiz", {}, &error), nullptr);
  EXPECT_NE(error.find("invalid CAN interface name"), std::string::npos) << error;
  EXPECT_EQ(SocketCanPort::open(nullptr, {}, nullptr), nullptr);  // error is optional
}

TEST(SocketCanOpen, ExplainsAKernelWithoutCan) {
  if (kernel_has_can()) GTEST_SKIP() << "this kernel has AF_CAN; see the tests below";
  std::string error;
  EXPECT_EQ(SocketCanPort::open("vcan0", {}, &error), nullptr);
  EXPECT_NE(error.find("socket(PF_CAN"), std::string::npos) << error;
  EXPECT_NE(error.find("(errno 97)"), std::string::npos) << error;
  EXPECT_NE(error.find("this kernel has no CAN; run under tools/with-vcan"), std::string::npos)
      << error;
}

TEST(SocketCanOpen, ExplainsAMissingInterface) {
  if (!kernel_has_can()) GTEST_SKIP() << "no AF_CAN in this kernel (errno 97)";
  std::string error;
  EXPECT_EQ(SocketCanPort::open("mrmnosuch0", {}, &error), nullptr);
  EXPECT_NE(error.find("interface mrmnosuch0 not found"), std::string::npos) << error;
  EXPECT_EQ(SocketCanPort::open("lo", {}, &error), nullptr);
  EXPECT_NE(error.find("not a CAN interface"), std::string::npos) << error;
}

TEST(SocketCanOpen, CarriesAFrameWhereVcan0IsUp) {
  if (!kernel_has_can()) GTEST_SKIP() << "no AF_CAN in this kernel (errno 97)";
  std::string error;
  auto a = SocketCanPort::open("vcan0", {}, &error);
  if (!a) GTEST_SKIP() << error;
  auto b = SocketCanPort::open("vcan0", {}, &error);
  ASSERT_NE(b, nullptr) << error;
  CanFrame f;
  f.id = 0x7A1;
  f.len = 3;
  f.data[0] = 1;
  f.data[2] = 3;
  ASSERT_EQ(a->hrt_send(f), CanTxResult::kOk);
  RxFrame rx;
  for (;;) {  // other processes may share vcan0: look for ours
    ASSERT_EQ(b->hrt_receive(&rx, 2000000000), CanRxResult::kFrame);
    if (rx.frame.id == 0x7A1) break;
  }
  EXPECT_EQ(rx.frame.len, 3);
  EXPECT_EQ(rx.frame.data[2], 3);
  EXPECT_NE(rx.timestamp_ns, 0);
}

}  // namespace
}  // namespace mrm
