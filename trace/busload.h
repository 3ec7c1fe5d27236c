// SPDX-License-Identifier: Apache-2.0
// Bits on the wire and bus load, worst-case bit stuffing (the canbusload
// convention, can-facts.md): classic 55 + 10n bits (11-bit id) or 80 + 10n
// (29-bit id), inter-frame space included. CAN FD is split into the
// arbitration phase (nominal bit rate) and the data phase (data bit rate when
// BRS is set). Pure functions; no allocation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware/ports/can_frame.h"
#include "sim_bus/bench_config.h"

namespace mrm::trace {

struct BusRates {
  double nominal_bps = 1e6;  // classic / FD arbitration phase
  double fd_data_bps = 5e6;  // FD data phase (frames with BRS)
};

struct FrameBits {
  double nominal_bits = 0.0;  // at the nominal rate (incl. stuffing, IFS)
  double data_bits = 0.0;     // at the data rate (FD with BRS only)
  double seconds(const BusRates& r) const {
    return nominal_bits / r.nominal_bps + data_bits / r.fd_data_bps;
  }
};

// The data bytes of an FD frame's length code (0..8, 12, 16, 20, 24, 32, 48, 64):
// a length in between occupies the next size up on the wire.
uint8_t fd_wire_len(uint8_t len) noexcept;

// Worst-case bits of one frame. An error frame counts as a classic frame with
// its 8 bytes (it is what candump logs, not what the wire carried).
FrameBits worst_case_bits(const CanFrame& f) noexcept;

// The bench's per-configuration load: per control cycle one SYNC (DLC 4) and,
// per joint, one SENSOR (8) and one COMMAND (5); per joint STATUS (8) and
// HEARTBEAT (1) at status_hz.
struct BusConfig {
  int joints = 2;
  double rate_hz = 1000.0;
  double status_hz = 10.0;
  bool fd = false;    // every frame as CAN FD with BRS
  bool auth = false;  // FD: the protected frames authenticated (wire_table.h auth_dlc)
};

struct ConfigLoad {
  double bits_per_cycle = 0.0;  // SYNC + joints x (SENSOR + COMMAND), nominal-equivalent
  double seconds_per_cycle = 0.0;
  double load = 0.0;  // fraction of the bus time, status traffic included
};

ConfigLoad config_load(const BusConfig& c, const BusRates& r) noexcept;
// The largest joint count whose load stays <= limit (0 if not even one fits).
int max_joints(BusConfig c, const BusRates& r, double limit) noexcept;

// The bus time of one joint-cycle (its SENSOR and its COMMAND, as FD frames
// with BRS) against two lower bounds for the same data: `two_frames`, the
// same two frames (one per sender, which a cycle cannot do without) with a
// data field exactly as long as the signals' bits (no byte padding); and
// `bits_only`, the signals' bits at the data rate with no frame around them.
struct JointCycleFd {
  int sensor_bits = 0, command_bits = 0;  // the signals' bits, CRC and alive counter included
  double layout_s = 0.0;
  double two_frames_s = 0.0;
  double bits_only_s = 0.0;
};
JointCycleFd joint_cycle_fd(const BusRates& r) noexcept;

// A bench's bus plan (bench file `bus:`): per bus its joints and the load
// they put on it as classic and as FD frames at the bench's rate and bit
// rates; the most joints one bus carries within the load limit, for both.
struct BusLoadRow {
  std::string interface;  // "" when the bench names none (one bus, any interface)
  int joints = 0;
  ConfigLoad classic, fd;
  bool fits = false;  // in the bench's own format, within the limit
};
struct BenchBusPlan {
  BusRates rates;
  double rate_hz = 1000.0, status_hz = 10.0, limit = 0.7;
  wire::BusFormat format = wire::BusFormat::kClassic;
  bool authenticated = false;  // bus.authenticate: the FD rows are authenticated frames
  std::vector<BusLoadRow> buses;
  int max_classic = 0, max_fd = 0;  // joints per bus within the limit
  bool fits = false;                // every bus
};
BenchBusPlan plan_bench_bus(const sim::BenchConfig& bench);

}  // namespace mrm::trace
