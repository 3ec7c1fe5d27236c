// SPDX-License-Identifier: Apache-2.0
// CONTACT: the joint's contact monitor, event driven (wire_table.h).
#include "firmware/protocol/codec.h"
#include "firmware/protocol/codec_fields.h"
#include "firmware/protocol/quantize.h"

namespace mrm {
using namespace codec_detail;  // NOLINT: the codec's own internals

namespace {
constexpr const Signal& kClassSignal = signal("CONTACT", "Class");
constexpr double kPeakLsbNm = signal("CONTACT", "PeakTorque").lsb;
constexpr int32_t kPeakMaxCounts = static_cast<int32_t>(signal("CONTACT", "PeakTorque").max_raw);
// Bits of byte 0 that no signal uses: zero on the wire.
constexpr uint8_t kContactReserved =
    static_cast<uint8_t>(~(mask_of("CONTACT", "Class") | mask_of("CONTACT", "Active")));
constexpr uint8_t kPulsesMax = static_cast<uint8_t>(signal("CONTACT", "Pulses").max_raw);
}  // namespace

EncodeResult encode_contact(uint8_t node, const ContactMsg& in, CanFrame* out,
                            BusFormat fmt) noexcept {
  if (!is_valid_node(node)) return EncodeResult::kBadNode;
  if (in.alive > kAliveMax || in.klass > kClassSignal.max_raw) return EncodeResult::kBadField;
  const Quantized peak = quantize(in.peak_torque_nm, kPeakLsbNm, kPeakMaxCounts);
  if (peak.status == QuantStatus::kNotFinite) return EncodeResult::kNotFinite;
  bool sat = peak.status == QuantStatus::kSaturated;
  CanFrame f = begin(contact_id(node), kContact, fmt);
  put(f.data, kContactClass, in.klass);
  put(f.data, kContactActive, in.active ? 1u : 0u);
  put(f.data, kContactEpisode, in.episode);
  put(f.data, kContactPeak, peak.counts);
  put(f.data, kContactDuration, saturated(kContactDuration, in.duration_cycles, &sat));
  put(f.data, kContactAlive, in.alive);
  put(f.data, kContactPulses, in.pulses > kPulsesMax ? kPulsesMax : in.pulses);
  seal(&f, kContactCrcByte);
  return finish(f, sat, out);
}

DecodeResult decode_contact(const CanFrame& f, uint8_t node, ContactMsg* out,
                            BusFormat fmt) noexcept {
  const DecodeResult r = check_sealed_node_frame(f, kContact, node, fmt, kContactCrcByte);
  if (r != DecodeResult::kOk) return r;
  const uint8_t klass = get(f.data, kContactClass);
  const int32_t peak = static_cast<int32_t>(get(f.data, kContactPeak));
  if (klass > kClassSignal.max_raw || peak < -kPeakMaxCounts ||
      (f.data[kContactClass.byte] & kContactReserved)) {
    return DecodeResult::kBadField;
  }
  out->klass = klass;
  out->active = get(f.data, kContactActive) != 0;
  out->episode = static_cast<uint8_t>(get(f.data, kContactEpisode));
  out->peak_torque_nm = static_cast<double>(peak) * kPeakLsbNm;
  out->duration_cycles = static_cast<uint32_t>(get(f.data, kContactDuration));
  out->pulses = get(f.data, kContactPulses);
  out->alive = get(f.data, kContactAlive);
  return DecodeResult::kOk;
}

}  // namespace mrm
