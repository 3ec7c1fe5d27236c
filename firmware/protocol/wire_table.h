// SPDX-License-Identifier: Apache-2.0
// The frames of the joint bus and their signals, declared once: COB-ID, DLC,
// sender, period, and for each signal its bit position, width, sign, scale,
// range, unit and meaning. wire_format.h takes the codec's constants from this
// table (at compile time), `mrm-wire-gen` (tools/mrm_wire_gen) writes the DBC
// (config/mrm.dbc) and PROTOCOL.md's frame tables from it, and
// tests/tools/mrm_wire_gen/wire_generated_test.sh fails when a committed file differs
// from what the table generates. To add a signal: add its row here, use it in
// the codec (codec.h/.cc) and its test, run `mrm-wire-gen --write` (docs/adding-a-signal.md).
//
// 11-bit ids, every multi-byte field little endian (DBC @1), bit numbering
// as the DBC's: bit b of byte k is start bit 8 k + b. A bench runs its bus in
// one of two formats (bench file `bus.format`, arm_config/arm_config.h):
// classic CAN, or CAN FD, where every frame is an FD frame with bit-rate
// switching (BRS) and length fd_dlc. The FD layouts keep the classic bytes
// (the same signals at the same bits, the same E2E): on FD the load of a
// frame is mostly its fixed cost at the arbitration rate (34 bits at 1 Mbit/s
// against 2 us per data byte at 5 Mbit/s), so a frame is as short as its
// signals allow and a joint sends one frame per direction per cycle; see
// PROTOCOL.md, "Bus load", for the minimum this reaches.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/protocol/enums.h"

namespace mrm {
namespace wire {

// Which value table (wire_values.h) a signal's values come from.
enum class Values : uint8_t {
  kNone,
  kNmtCommand,
  kNmtState,
  kDriveState,
  kFaultCode,
  kStatusPage,
  kEmcyCode,
};

// The format of a bench's bus (the frames' FDF and BRS bits, and which
// length a decoder requires: dlc or fd_dlc).
enum class BusFormat : uint8_t { kClassic, kFd };

// Who sends a frame (DBC node names: MASTER, CTRL_J<n>, MODULE_J<n>).
enum class Sender : uint8_t { kMaster, kController, kModule };

// A signal's place in a multiplexed frame (STATUS): the multiplexer itself, a
// signal present on one page, or a signal of every page.
constexpr int8_t kEveryPage = -1;
constexpr int8_t kMultiplexer = -2;

// The physical range of a scaled signal: +-max_counts * lsb (the most negative
// raw value is reserved as invalid, so the range is symmetric).
struct Signal {
  const char* name;   // DBC signal name
  uint8_t start_bit;  // DBC start bit (little endian)
  uint8_t bits;       // width
  bool is_signed;     // two's complement
  double lsb;         // physical units per count (1 for raw fields)
  int64_t min_raw;    // the valid raw range
  int64_t max_raw;
  const char* unit;  // "" for raw fields
  int8_t page;       // kEveryPage, kMultiplexer or the page number
  bool to_receiver;  // DBC receiver: the frame's other end, else Vector__XXX
  Values values;     // value table, if any
  const char* doc;   // meaning: PROTOCOL.md's column and the DBC's comment
};

struct Message {
  const char* name;  // DBC message name (per node: NAME_J<n>)
  uint32_t base_id;  // COB-ID, + node id when per_node
  bool per_node;
  uint8_t dlc;     // exact: a decoder rejects any other length
  uint8_t fd_dlc;  // the same on a CAN FD bus (a valid FD length: 0..8, 12, 16, ..., 64)
  Sender sender;
  uint16_t cycle_ms;  // 0 = event driven (DBC GenMsgCycleTime)
  bool e2e;           // CRC-8H2F + alive counter
  const char* path;   // from -> to, for PROTOCOL.md
  const char* doc;    // the DBC's message comment
  const Signal* signals;
  uint8_t signal_count;
};

// Raw-range shorthands. The enumerated signals' ranges are their value
// tables' (enums.h: kDriveStateMax, kFaultCodeMax, kStatusPageMax).
constexpr int64_t umax(int bits) { return (int64_t{1} << bits) - 1; }
constexpr int64_t smax(int bits) { return (int64_t{1} << (bits - 1)) - 1; }

// clang-format off
inline constexpr Signal kNmtSignals[] = {
  {"Command", 0, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNmtCommand,
   "NMT command."},
  {"Node", 8, 8, false, 1, 0, 63, "", kEveryPage, false, Values::kNone,
   "Target node id 1..63, 0 = all nodes."},
};
inline constexpr Signal kSyncSignals[] = {
  {"Counter", 0, 32, false, 1, 0, umax(32), "", kEveryPage, false, Values::kNone,
   "u32 little endian, the absolute cycle index, +1 per cycle, wraps 4294967295 -> 0. The "
   "Cycle signals of SENSOR, COMMAND and EMCY carry Counter & 0xFF."},
};
inline constexpr Signal kSensorSignals[] = {
  {"Position", 0, 24, true, 7.7e-6, -smax(24), smax(24), "rad", kEveryPage, true, Values::kNone,
   "Joint position, encoder resolution 7.7e-6 rad; raw -8388608 is reserved (invalid)."},
  {"JointTorque", 24, 16, true, 1e-3, -smax(16), smax(16), "Nm", kEveryPage, true, Values::kNone,
   "Link-side joint torque; raw -32768 reserved."},
  {"Cycle", 40, 8, false, 1, 0, umax(8), "", kEveryPage, true, Values::kNone,
   "Low byte of the SYNC Counter this frame answers (SYNC Counter & 0xFF)."},
  {"AliveCounter", 48, 4, false, 1, 0, 15, "", kEveryPage, true, Values::kNone,
   "E2E alive counter 0..15, +1 per frame."},
  {"EncoderFault", 52, 1, false, 1, 0, 1, "", kEveryPage, true, Values::kNone,
   "The sensor board's encoder reports a fault."},
  {"TorqueSensorFault", 53, 1, false, 1, 0, 1, "", kEveryPage, true, Values::kNone,
   "The sensor board's torque sensor reports a fault."},
  {"AmpWatchdog", 54, 1, false, 1, 0, 1, "", kEveryPage, true, Values::kNone,
   "The amplifier's command watchdog tripped (it switched itself off)."},
  {"Crc", 56, 8, false, 1, 0, umax(8), "", kEveryPage, true, Values::kNone,
   "CRC-8H2F (poly 0x2F, init 0xFF, xorout 0xFF) over the CAN id (2 bytes LE) and bytes 0..6."},
};
inline constexpr Signal kMotorSignals[] = {
  {"MotorPosition", 0, 24, true, 1e-6, -smax(24), smax(24), "rad", kEveryPage, true, Values::kNone,
   "Motor encoder angle / gear ratio (link-equivalent rotor angle), 1e-6 rad; raw -8388608 is "
   "reserved (invalid)."},
  {"Cycle", 24, 8, false, 1, 0, umax(8), "", kEveryPage, true, Values::kNone,
   "Low byte of the SYNC Counter this frame answers (SYNC Counter & 0xFF)."},
  {"AliveCounter", 32, 4, false, 1, 0, 15, "", kEveryPage, true, Values::kNone,
   "E2E alive counter 0..15, +1 per frame."},
  {"Crc", 40, 8, false, 1, 0, umax(8), "", kEveryPage, true, Values::kNone,
   "CRC-8H2F over the CAN id (2 bytes LE) and bytes 0..4."},
};
inline constexpr Signal kCommandSignals[] = {
  {"MotorTorque", 0, 16, true, 2e-5, -smax(16), smax(16), "Nm", kEveryPage, true, Values::kNone,
   "Motor-side torque command; raw -32768 reserved."},
  {"Cycle", 16, 8, false, 1, 0, umax(8), "", kEveryPage, true, Values::kNone,
   "Low byte of the SYNC Counter this frame answers (SYNC Counter & 0xFF)."},
  {"AliveCounter", 24, 4, false, 1, 0, 15, "", kEveryPage, true, Values::kNone,
   "E2E alive counter 0..15, +1 per frame."},
  {"TorqueEnable", 28, 1, false, 1, 0, 1, "", kEveryPage, true, Values::kNone,
   "0 = amplifier off."},
  {"Crc", 32, 8, false, 1, 0, umax(8), "", kEveryPage, true, Values::kNone,
   "CRC-8H2F over the CAN id (2 bytes LE) and bytes 0..3."},
};
inline constexpr Signal kStatusSignals[] = {
  {"Page", 52, 4, false, 1, 0, kStatusPageMax, "", kMultiplexer, false, Values::kStatusPage,
   "Multiplexer: which page this frame carries; pages alternate."},
  {"DriveState", 0, 8, false, 1, 0, kDriveStateMax, "", 0, false, Values::kDriveState,
   "Drive state."},
  {"FaultCode", 8, 8, false, 1, 0, kFaultCodeMax, "", 0, false, Values::kFaultCode,
   "Latched fault; cleared by NMT reset node."},
  {"TorqueLimitActive", 24, 1, false, 1, 0, 1, "", 0, false, Values::kNone,
   "The command is at its torque limit."},
  {"VelocityLimitActive", 25, 1, false, 1, 0, 1, "", 0, false, Values::kNone,
   "The velocity limit acts."},
  {"PositionLimitActive", 26, 1, false, 1, 0, 1, "", 0, false, Values::kNone,
   "The position limit acts."},
  {"MissedCycles", 32, 8, false, 1, 0, umax(8), "", 0, false, Values::kNone,
   "Cycles without a fresh sample; saturates at 255."},
  {"RejectedFrames", 40, 8, false, 1, 0, umax(8), "", 0, false, Values::kNone,
   "Frames refused by the E2E or range checks; saturates at 255."},
  {"WakeLatencyP99", 0, 16, false, 1, 0, umax(16), "us", 1, false, Values::kNone,
   "The loop's wake-up latency, 99th percentile; saturates."},
  {"WakeLatencyMax", 16, 16, false, 1, 0, umax(16), "us", 1, false, Values::kNone,
   "The loop's wake-up latency, maximum; saturates."},
  {"ComputeMax", 32, 16, false, 1, 0, umax(16), "us", 1, false, Values::kNone,
   "The longest cycle computation; saturates."},
  {"AliveCounter", 48, 4, false, 1, 0, 15, "", kEveryPage, false, Values::kNone,
   "E2E alive counter 0..15, +1 per frame."},
  {"Crc", 56, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNone,
   "CRC-8H2F over the CAN id (2 bytes LE) and bytes 0..6."},
};
inline constexpr Signal kEmcySignals[] = {
  {"ErrorCode", 0, 16, false, 1, 0, umax(16), "", kEveryPage, false, Values::kEmcyCode,
   "CANopen error code."},
  {"ErrorRegister", 16, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNone,
   "CiA 301 error register: bit0 generic, bit1 current, bit2 voltage, bit3 temperature, bit4 "
   "communication, bit5 device profile, bit7 manufacturer."},
  {"FaultCode", 24, 8, false, 1, 0, kFaultCodeMax, "", kEveryPage, false, Values::kFaultCode,
   "Project fault code."},
  {"Cycle", 32, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNone,
   "SYNC Counter & 0xFF at the fault."},
  {"Detail", 40, 24, false, 1, 0, umax(24), "", kEveryPage, false, Values::kNone,
   "Detail of the fault (e.g. a count); saturates."},
};
inline constexpr Signal kContactSignals[] = {
  {"Class", 0, 4, false, 1, 0, 3, "", kEveryPage, false, Values::kNone,
   "The episode's class: 0 none, 1 tap, 2 handshake, 3 beating (firmware/interaction/"
   "contact_monitor.h); final when Active is 0."},
  {"Active", 4, 1, false, 1, 0, 1, "", kEveryPage, false, Values::kNone,
   "1: the episode is open (sent at its onset and when its class changes); 0: it ended."},
  {"Episode", 8, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNone,
   "The joint's episode counter, wraps 255 -> 0."},
  {"PeakTorque", 16, 16, true, 0.01, -smax(16), smax(16), "Nm", kEveryPage, false, Values::kNone,
   "The episode's largest contact torque estimate so far, signed, link side (mode B reads "
   "gear_ratio times the motor-side torque); saturates, raw -32768 reserved."},
  {"Duration", 32, 16, false, 1, 0, umax(16), "cycles", kEveryPage, false, Values::kNone,
   "From the onset to the end of the episode's last lobe so far; saturates."},
  {"AliveCounter", 48, 4, false, 1, 0, 15, "", kEveryPage, false, Values::kNone,
   "E2E alive counter 0..15, +1 per frame."},
  {"Pulses", 52, 4, false, 1, 0, 15, "", kEveryPage, false, Values::kNone,
   "The episode's pulses (lobes) so far; saturates at 15."},
  {"Crc", 56, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNone,
   "CRC-8H2F over the CAN id (2 bytes LE) and bytes 0..6."},
};
inline constexpr Signal kHeartbeatSignals[] = {
  {"NmtState", 0, 8, false, 1, 0, umax(8), "", kEveryPage, false, Values::kNmtState,
   "NMT state."},
};

template <size_t N>
constexpr uint8_t count_of(const Signal (&)[N]) { return static_cast<uint8_t>(N); }

inline constexpr Message kMessages[] = {
  {"NMT", 0x000, false, 2, 2, Sender::kMaster, 0, false, "master -> all",
   "NMT module control (CiA 301). Node 0 addresses all joints.",
   kNmtSignals, count_of(kNmtSignals)},
  {"SYNC", 0x080, false, 4, 4, Sender::kMaster, 1, false, "master -> all",
   "Starts each control cycle. Counter is the 32-bit cycle index, bench time = Counter * 1 ms; "
   "wraps 4294967295 -> 0 (CANopen SYNC: 0 or 1 byte, 1..240).",
   kSyncSignals, count_of(kSyncSignals)},
  {"SENSOR", 0x180, true, 8, 8, Sender::kModule, 1, true,
   "sensor board / simulated module -> joint controller",
   "sensor sample (TPDO1-style), answers SYNC Cycle. E2E protected.",
   kSensorSignals, count_of(kSensorSignals)},
  {"MOTOR", 0x380, true, 6, 6, Sender::kModule, 1, true,
   "sensor board / simulated module -> joint controller",
   "motor encoder sample (TPDO3-style), only from a module with a motor encoder "
   "(position_sensors motor or both); sent before the SENSOR frame of the same cycle. E2E "
   "protected.",
   kMotorSignals, count_of(kMotorSignals)},
  {"COMMAND", 0x200, true, 5, 5, Sender::kController, 1, true,
   "joint controller -> amplifier / simulated module",
   "motor torque command (RPDO1-style), answers SYNC Cycle. E2E protected.",
   kCommandSignals, count_of(kCommandSignals)},
  {"STATUS", 0x280, true, 8, 8, Sender::kController, 100, true, "joint -> all",
   "status, one page per frame, pages alternate. E2E protected.",
   kStatusSignals, count_of(kStatusSignals)},
  {"EMCY", 0x080, true, 8, 8, Sender::kController, 0, false, "joint -> all",
   "emergency (CiA 301 EMCY), event driven, not CRC protected.",
   kEmcySignals, count_of(kEmcySignals)},
  {"CONTACT", 0x480, true, 8, 8, Sender::kController, 0, true, "joint -> all",
   "the joint's contact monitor (firmware/interaction), event driven: an episode's onset, a "
   "change of its class, its end. E2E protected.",
   kContactSignals, count_of(kContactSignals)},
  {"HEARTBEAT", 0x700, true, 1, 1, Sender::kController, 100, false, "joint -> all",
   "heartbeat (CiA 301).",
   kHeartbeatSignals, count_of(kHeartbeatSignals)},
};
// clang-format on

// ---- Compile-time lookups (for wire_format.h's constants) ------------------
// Declared, never defined: a lookup that fails reaches one of these, which is
// not a constant expression (the compile fails, naming it), and at run time
// would not link. Tools iterate kMessages instead of looking names up.
const Message& no_such_message(const char* msg);
const Signal& no_such_signal(const char* msg, const char* sig);
uint8_t signal_not_byte_aligned(const char* msg, const char* sig);
uint8_t field_spans_bytes(const char* msg, const char* sig);

constexpr bool same_name(const char* a, const char* b) {
  while (*a != '\0' && *a == *b) {
    ++a;
    ++b;
  }
  return *a == *b;
}

constexpr const Message& message(const char* name) {
  for (const Message& m : kMessages) {
    if (same_name(m.name, name)) return m;
  }
  return no_such_message(name);
}

constexpr const Signal& signal(const char* msg, const char* sig) {
  const Message& m = message(msg);
  for (uint8_t i = 0; i < m.signal_count; ++i) {
    if (same_name(m.signals[i].name, sig)) return m.signals[i];
  }
  return no_such_signal(msg, sig);
}

// The first byte of a byte-aligned signal; a signal that is not byte aligned
// fails the compile where a byte position is asked of it.
constexpr uint8_t byte_of(const char* msg, const char* sig) {
  const Signal& s = signal(msg, sig);
  if (s.start_bit % 8 != 0) return signal_not_byte_aligned(msg, sig);
  return static_cast<uint8_t>(s.start_bit / 8);
}

// A frame's exact length on a bus of this format.
constexpr uint8_t dlc_for(const Message& m, BusFormat f) {
  return f == BusFormat::kFd ? m.fd_dlc : m.dlc;
}

// The mask of a bit field within its byte.
constexpr uint8_t mask_of(const char* msg, const char* sig) {
  const Signal& s = signal(msg, sig);
  if (s.start_bit / 8 != (s.start_bit + s.bits - 1) / 8) return field_spans_bytes(msg, sig);
  return static_cast<uint8_t>(((1u << s.bits) - 1u) << (s.start_bit % 8));
}

// Where the codec reads and writes a signal. A field of whole bytes (little
// endian), with its sign and largest valid raw value (where an unsigned
// count saturates); a signal that is not whole bytes fails the compile.
struct ByteField {
  uint8_t byte;  // the first
  uint8_t bytes;
  bool is_signed;
  uint32_t max_raw;
};
uint8_t field_not_whole_bytes(const char* msg, const char* sig);
constexpr ByteField byte_field(const char* msg, const char* sig) {
  const Signal& s = signal(msg, sig);
  if (s.bits % 8 != 0) return {field_not_whole_bytes(msg, sig), 0, false, 0};
  return {byte_of(msg, sig), static_cast<uint8_t>(s.bits / 8), s.is_signed,
          static_cast<uint32_t>(s.max_raw)};
}
// A field inside one byte: the byte, the place of its lowest bit, its mask.
struct BitField {
  uint8_t byte;
  uint8_t shift;
  uint8_t mask;
};
constexpr BitField bit_field(const char* msg, const char* sig) {
  const Signal& s = signal(msg, sig);
  return {static_cast<uint8_t>(s.start_bit / 8), static_cast<uint8_t>(s.start_bit % 8),
          mask_of(msg, sig)};
}

// The table is well formed: every signal inside its frame's DLC, no two
// signals of the same page on the same bit, every raw range inside its width.
constexpr bool pages_meet(int8_t a, int8_t b) { return a < 0 || b < 0 || a == b; }
constexpr bool is_fd_length(uint8_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 ||
         len == 64;
}
constexpr bool table_is_well_formed() {
  for (const Message& m : kMessages) {
    if (m.dlc > 8 || !is_fd_length(m.fd_dlc) || m.fd_dlc < m.dlc) return false;
    for (uint8_t i = 0; i < m.signal_count; ++i) {
      const Signal& a = m.signals[i];
      if (a.start_bit + a.bits > 8 * m.dlc) return false;
      const int64_t hi = a.is_signed ? smax(a.bits) : umax(a.bits);
      if (a.max_raw > hi || a.min_raw < (a.is_signed ? -hi - 1 : 0)) return false;
      for (uint8_t k = i + 1; k < m.signal_count; ++k) {
        const Signal& b = m.signals[k];
        const bool apart =
            a.start_bit + a.bits <= b.start_bit || b.start_bit + b.bits <= a.start_bit;
        if (!apart && pages_meet(a.page, b.page)) return false;
      }
    }
  }
  return true;
}
static_assert(table_is_well_formed(),
              "wire_table.h: a signal overlaps another or leaves its frame");

}  // namespace wire
}  // namespace mrm
