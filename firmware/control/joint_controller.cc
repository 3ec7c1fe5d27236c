#include "firmware/control/joint_controller.h"

#include <cstring>
#include <initializer_list>

namespace mrm::control {

const char* to_string(ControllerKind k) noexcept {
  switch (k) {
    case ControllerKind::kAdrc:
      return "adrc";
    case ControllerKind::kBaselineSgn:
      return "baseline-sgn";
    case ControllerKind::kBaselineSat:
      return "baseline-sat";
  }
  return "?";
}

bool parse_controller_kind(const char* text, ControllerKind* out) noexcept {
  for (ControllerKind k :
       {ControllerKind::kAdrc, ControllerKind::kBaselineSgn, ControllerKind::kBaselineSat}) {
    if (std::strcmp(text, to_string(k)) == 0) {
      *out = k;
      return true;
    }
  }
  return false;
}

}  // namespace mrm::control
