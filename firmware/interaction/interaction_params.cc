// SPDX-License-Identifier: Apache-2.0
#include "firmware/interaction/interaction_params.h"

namespace mrm::interaction {

MRM_DEFINE_PARAM_TABLE(interaction_param_table, InteractionParams, MRM_INTERACTION_PARAMS)

}  // namespace mrm::interaction
