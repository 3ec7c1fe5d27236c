// Bits on the wire and bus load, worst-case bit stuffing (the canbusload
// convention, can-facts.md): classic 55 + 10n bits (11-bit id) or 80 + 10n
// (29-bit id), inter-frame space included. CAN FD is split into the
// arbitration phase (nominal bit rate) and the data phase (data bit rate when
// BRS is set). Pure functions; no allocation.
#pragma once

#include <cstdint>

#include "firmware/ports/can_frame.h"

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
  bool fd = false;  // every frame as CAN FD with BRS
};

struct ConfigLoad {
  double bits_per_cycle = 0.0;  // SYNC + joints x (SENSOR + COMMAND), nominal-equivalent
  double seconds_per_cycle = 0.0;
  double load = 0.0;  // fraction of the bus time, status traffic included
};

ConfigLoad config_load(const BusConfig& c, const BusRates& r) noexcept;
// The largest joint count whose load stays <= limit (0 if not even one fits).
int max_joints(BusConfig c, const BusRates& r, double limit) noexcept;

}  // namespace mrm::trace
