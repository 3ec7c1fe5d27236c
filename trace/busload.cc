// SPDX-License-Identifier: Apache-2.0
#include "trace/busload.h"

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

// The data phase of an FD frame whose data field is `payload_bits` long:
// ESI, DLC, data (dynamically stuffed), then the stuff count (4) and the CRC
// (17 up to 16 bytes, 21 above) with a fixed stuff bit every 4 bits plus one
// before the stuff count.
double fd_data_phase_bits(double payload_bits) {
  const double dyn = 1.0 + 4.0 + payload_bits;
  const double crc = payload_bits > 16 * 8 ? 21.0 : 17.0;
  const double fixed_crc = 4.0 + crc + (4.0 + crc + 3.0) / 4.0;
  return dyn + stuff(dyn + 1) + fixed_crc;
}

// The rest of an FD frame, at the nominal rate: arbitration (SOF, id (+ SRR,
// IDE, 18-bit id ext), RRS, IDE/r1, FDF, res, BRS), stuffed; the tail (CRC
// delimiter, ACK slot, ACK delimiter, EOF 7, IFS 3).
double fd_nominal_bits(bool extended) {
  const double arb = extended ? 36.0 : 17.0;
  const double tail = 13.0;
  return arb + stuff(arb) + tail;
}

FrameBits fd_bits(const CanFrame& f) {
  const double data_phase = fd_data_phase_bits(8.0 * fd_wire_len(f.len));
  FrameBits b;
  b.nominal_bits = fd_nominal_bits(f.flags & CanFrame::kFlagExtended);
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
// The table's rows, looked up at compile time (wire_table.h).
constexpr const wire::Message& kSyncMsg = wire::message("SYNC");
constexpr const wire::Message& kSensorMsg = wire::message("SENSOR");
constexpr const wire::Message& kCommandMsg = wire::message("COMMAND");
constexpr const wire::Message& kStatusMsg = wire::message("STATUS");
constexpr const wire::Message& kHeartbeatMsg = wire::message("HEARTBEAT");

double frame_seconds(uint8_t dlc, bool fd, const BusRates& r) {
  CanFrame f;
  f.len = dlc;
  f.flags = fd ? (CanFrame::kFlagFd | CanFrame::kFlagBrs) : 0;
  return worst_case_bits(f).seconds(r);
}
}  // namespace

ConfigLoad config_load(const BusConfig& c, const BusRates& r) noexcept {
  using namespace wire;
  const BusFormat f = c.fd ? BusFormat::kFd : BusFormat::kClassic;
  auto t = [&](const Message& m) {
    return frame_seconds(c.fd && c.auth && m.auth_dlc ? m.auth_dlc : dlc_for(m, f), c.fd, r);
  };
  const double sync = t(kSyncMsg);
  const double per_joint = t(kSensorMsg) + t(kCommandMsg);
  const double status = t(kStatusMsg) + t(kHeartbeatMsg);
  ConfigLoad out;
  out.seconds_per_cycle = sync + c.joints * per_joint;
  out.bits_per_cycle = out.seconds_per_cycle * r.nominal_bps;
  out.load = out.seconds_per_cycle * c.rate_hz + c.joints * status * c.status_hz;
  return out;
}

namespace {
int signal_bits(const wire::Message& m) {
  int bits = 0;
  for (uint8_t i = 0; i < m.signal_count; ++i) bits += m.signals[i].bits;
  return bits;
}
double fd_seconds_for_bits(double payload_bits, const BusRates& r) {
  return fd_nominal_bits(false) / r.nominal_bps + fd_data_phase_bits(payload_bits) / r.fd_data_bps;
}
}  // namespace

JointCycleFd joint_cycle_fd(const BusRates& r) noexcept {
  JointCycleFd j;
  const wire::Message& sensor = kSensorMsg;
  const wire::Message& command = kCommandMsg;
  j.sensor_bits = signal_bits(sensor);
  j.command_bits = signal_bits(command);
  j.layout_s = frame_seconds(sensor.fd_dlc, true, r) + frame_seconds(command.fd_dlc, true, r);
  j.two_frames_s = fd_seconds_for_bits(j.sensor_bits, r) + fd_seconds_for_bits(j.command_bits, r);
  j.bits_only_s = (j.sensor_bits + j.command_bits) / r.fd_data_bps;
  return j;
}

BenchBusPlan plan_bench_bus(const sim::BenchConfig& bench) {
  BenchBusPlan p;
  p.rates = BusRates{bench.bus.bitrate_bps, bench.bus.data_bitrate_bps};
  p.rate_hz = 1.0 / bench.period_s;
  p.status_hz = p.rate_hz / bench.safety.status_every_cycles;
  p.limit = bench.bus.load_limit;
  p.format = bench.bus.format;
  p.authenticated = bench.bus.authenticate;
  std::vector<std::pair<std::string, int>> buses;
  for (const sim::BusSegment& s : bench.bus.buses)
    buses.emplace_back(s.interface, static_cast<int>(s.joints.size()));
  if (buses.empty()) buses.emplace_back("", bench.plant.n);
  BusConfig c;
  c.rate_hz = p.rate_hz;
  c.status_hz = p.status_hz;
  c.auth = p.authenticated;
  p.fits = true;
  for (const auto& [iface, n] : buses) {
    BusLoadRow row;
    row.interface = iface;
    row.joints = n;
    c.joints = n;
    c.fd = false;
    row.classic = config_load(c, p.rates);
    c.fd = true;
    row.fd = config_load(c, p.rates);
    const ConfigLoad& own = p.format == wire::BusFormat::kFd ? row.fd : row.classic;
    row.fits = own.load <= p.limit + 1e-12;
    p.fits = p.fits && row.fits;
    p.buses.push_back(row);
  }
  c.fd = false;
  p.max_classic = max_joints(c, p.rates, p.limit);
  c.fd = true;
  p.max_fd = max_joints(c, p.rates, p.limit);
  return p;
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
