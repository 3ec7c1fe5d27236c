# SPDX-License-Identifier: Apache-2.0
"""tools/soak in parts: inner (one boot of user-mode Linux running the arm and its
restarts), report (the counters, memory, jitter and anomalies of the evidence)."""
