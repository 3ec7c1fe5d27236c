# SPDX-License-Identifier: Apache-2.0
"""tools/fault-matrix in parts: rows (the faults), inner (one boot of
user-mode Linux running them), trace (the bus recording read), analysis (one
row's figures), report (the table and the plot)."""
