# SPDX-License-Identifier: Apache-2.0
# A bench file whose key a is given twice (tests/tools/mrm_joint/bad_input.txt).
a: 1
b: 2
a: 3
