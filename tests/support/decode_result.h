// SPDX-License-Identifier: Apache-2.0
// What a decoder makes of a frame, the decoded message dropped: for the tests
// and checks that ask only whether a frame of a node's type is accepted.
#ifndef MRM_TESTS_SUPPORT_DECODE_RESULT_H_
#define MRM_TESTS_SUPPORT_DECODE_RESULT_H_

#include <cstdint>

#include "firmware/protocol/codec.h"

namespace mrm::test {

template <typename Msg>
using NodeDecoder = DecodeResult (*)(const CanFrame&, uint8_t, Msg*, BusFormat) noexcept;

// decode_result<SensorMsg, decode_sensor>(f, node, fmt) and so on for every
// decoder with a node.
template <typename Msg, NodeDecoder<Msg> Decode>
DecodeResult decode_result(const CanFrame& f, uint8_t node, BusFormat fmt) noexcept {
  Msg m;
  return Decode(f, node, &m, fmt);
}

// The same on the classic bus.
template <typename Msg, NodeDecoder<Msg> Decode>
DecodeResult decode_result_classic(const CanFrame& f, uint8_t node) noexcept {
  return decode_result<Msg, Decode>(f, node, kClassic);
}

}  // namespace mrm::test

#endif  // MRM_TESTS_SUPPORT_DECODE_RESULT_H_
