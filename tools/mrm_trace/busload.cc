#include "tools/mrm_trace/busload.h"

#include "firmware/protocol/wire_format.h"

namespace mrm::trace {

uint8_t fd_wire_len(uint8_t len) noexcept {
  static constexpr uint8_t kSizes[] = {12, 16, 20, 24, 32, 48, 64};
  if (len <= 8) return len;
  for (uint8_t s : kSizes) {
    if (len <= s) return s;
  }
  return 64;
}

namespace {

// Worst-case dynamic stuffing: one stuff bit after every 4 bits once the
// first 5 equal bits went by, i.e. floor((n - 1) / 4) for n stuffable bits
// (canbusload rounds the same way and lands on 55 + 10n / 80 + 10n).
double stuff(double n) { return n <= 1 ? 0.0 : static_cast<double>(static_cast<int>((n - 1) / 4)); }

FrameBits classic_bits(const CanFrame& f) {
  // canbusload's integers: 47 fixed bits + 8n of which 34 + 8n are stuffable
  // (11-bit id), 67 + 8n with 54 + 8n stuffable (29-bit id), IFS included;
  // a stuff bit per 4 stuffable bits gives 55 + 10n and 80 + 10n.
  const double n = (f.flags & CanFrame::kFlagRemote) ? 0.0 : (f.len > 8 ? 8 : f.len);
  FrameBits b;
  b.nominal_bits = ((f.flags & CanFrame::kFlagExtended) ? 80.0 : 55.0) + 10.0 * n;
  return b;
}

FrameBits fd_bits(const CanFrame& f) {
  const bool ext = f.flags & CanFrame::kFlagExtended;
  const double n = fd_wire_len(f.len);
  // Arbitration: SOF, id (+ SRR, IDE, 18-bit id ext), RRS, IDE/r1, FDF, res, BRS.
  const double arb = ext ? 36.0 : 17.0;
  // Data phase: ESI, DLC, data (dynamically stuffed), then the stuff count
  // (4) and the CRC (17 up to 16 bytes, 21 above) with a fixed stuff bit
  // every 4 bits plus one before the stuff count.
  const double dyn = 1.0 + 4.0 + 8.0 * n;
  const double crc = n > 16 ? 21.0 : 17.0;
  const double fixed_crc = 4.0 + crc + (4.0 + crc + 3.0) / 4.0;
  // Tail at the nominal rate: CRC delimiter, ACK slot, ACK delimiter, EOF 7, IFS 3.
  const double tail = 13.0;
  FrameBits b;
  const double data_phase = dyn + stuff(dyn + 1) + fixed_crc;
  b.nominal_bits = arb + stuff(arb) + tail;
  if (f.flags & CanFrame::kFlagBrs) {
    b.data_bits = data_phase;
  } else {
    b.nominal_bits += data_phase;
  }
  return b;
}

}  // namespace

FrameBits worst_case_bits(const CanFrame& f) noexcept {
  if ((f.flags & CanFrame::kFlagFd) && !(f.flags & CanFrame::kFlagError)) return fd_bits(f);
  if (f.flags & CanFrame::kFlagError) {
    CanFrame e = f;
    e.len = 8;
    e.flags = CanFrame::kFlagExtended;
    return classic_bits(e);
  }
  return classic_bits(f);
}

namespace {
double frame_seconds(uint8_t dlc, bool fd, const BusRates& r) {
  CanFrame f;
  f.len = dlc;
  f.flags = fd ? (CanFrame::kFlagFd | CanFrame::kFlagBrs) : 0;
  return worst_case_bits(f).seconds(r);
}
}  // namespace

ConfigLoad config_load(const BusConfig& c, const BusRates& r) noexcept {
  using namespace wire;
  const double sync = frame_seconds(kSyncDlc, c.fd, r);
  const double per_joint = frame_seconds(kSensorDlc, c.fd, r) + frame_seconds(kCommandDlc, c.fd, r);
  const double status = frame_seconds(kStatusDlc, c.fd, r) + frame_seconds(kHeartbeatDlc, c.fd, r);
  ConfigLoad out;
  out.seconds_per_cycle = sync + c.joints * per_joint;
  out.bits_per_cycle = out.seconds_per_cycle * r.nominal_bps;
  out.load = out.seconds_per_cycle * c.rate_hz + c.joints * status * c.status_hz;
  return out;
}

int max_joints(BusConfig c, const BusRates& r, double limit) noexcept {
  int best = 0;
  for (int n = 1; n <= wire::kMaxNode; ++n) {
    c.joints = n;
    if (config_load(c, r).load > limit + 1e-12) break;
    best = n;
  }
  return best;
}

}  // namespace mrm::trace
