// SPDX-License-Identifier: Apache-2.0
// SocketCanPort's send path.
#include "hal/socketcan_port.h"

#include <errno.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>

#include <cstring>

#include "hal/socketcan_internal.h"

namespace mrm {

// HARD-REAL-TIME: stack buffers only, one syscall, no errno-to-string work.
CanTxResult SocketCanPort::hrt_send(const CanFrame& frame) noexcept {
  const bool extended = frame.flags & CanFrame::kFlagExtended;
  const bool is_error = frame.flags & CanFrame::kFlagError;
  canid_t can_id;
  bool valid;
  if (is_error) {
    valid = options_.allow_error_frame_tx && (frame.id & ~CAN_ERR_MASK) == 0 &&
            !(frame.flags & CanFrame::kFlagFd);
    can_id = frame.id | CAN_ERR_FLAG;
  } else if (extended) {
    valid = frame.id <= CAN_EFF_MASK;
    can_id = frame.id | CAN_EFF_FLAG;
  } else {
    valid = frame.id <= CAN_SFF_MASK;
    can_id = frame.id;
  }
  socketcan::FrameBuffer buf;
  size_t size;
  if (frame.flags & CanFrame::kFlagFd) {
    // CAN FD has no remote frames; lengths that are no DLC value are padded by the driver.
    valid = valid && options_.fd_frames && frame.len <= CANFD_MAX_DLEN &&
            !(frame.flags & CanFrame::kFlagRemote);
    memset(&buf.fd, 0, sizeof(buf.fd));
    buf.fd.can_id = can_id;
    buf.fd.len = frame.len;
    buf.fd.flags = (frame.flags & CanFrame::kFlagBrs) ? CANFD_BRS : 0;
    if (valid) memcpy(buf.fd.data, frame.data, frame.len);
    size = CANFD_MTU;
  } else {
    valid = valid && frame.len <= CAN_MAX_DLEN;
    memset(&buf.classic, 0, sizeof(buf.classic));
    buf.classic.can_id = can_id | ((frame.flags & CanFrame::kFlagRemote) ? CAN_RTR_FLAG : 0);
    buf.classic.len = frame.len;
    if (valid) memcpy(buf.classic.data, frame.data, frame.len);
    size = CAN_MTU;
  }
  if (!valid) {
    tx_errors_.fetch_add(1, std::memory_order_relaxed);
    return CanTxResult::kError;
  }
  for (int attempt = 0; attempt < 3; ++attempt) {  // EINTR only; never waits for space
    const ssize_t n = ::send(fd_, &buf, size, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(size)) {
      tx_frames_.fetch_add(1, std::memory_order_relaxed);
      return CanTxResult::kOk;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
      tx_queue_full_.fetch_add(1, std::memory_order_relaxed);
      return CanTxResult::kQueueFull;
    }
    break;
  }
  tx_errors_.fetch_add(1, std::memory_order_relaxed);
  return CanTxResult::kError;
}

}  // namespace mrm
