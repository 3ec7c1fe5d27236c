# SPDX-License-Identifier: Apache-2.0
# The per-joint firmware: knows nothing of Linux. No heap, no exceptions, no OS
# calls on the control path; fixed-size Eigen. ports/ and util/ are headers.
add_subdirectory(control)
add_subdirectory(interaction)
add_subdirectory(protocol)
add_subdirectory(auth)
add_subdirectory(module)
add_subdirectory(mcu)
