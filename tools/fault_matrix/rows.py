# SPDX-License-Identifier: Apache-2.0
"""The matrix's rows: each a fault the kernel (or mrm-sim, or cangen) makes."""

# name: (netem/tc setup, extra action). kind "netem": args for one root netem.
ROWS = {
    "clean_1": ("clean", ""),
    "loss_1pct": ("netem", "loss 1%"),
    "loss_2pct": ("netem", "loss 2%"),
    "loss_5pct": ("netem", "loss 5%"),
    "burst_ge": ("netem", "loss gemodel 1% 30% 100% 0%"),
    "clean_2": ("clean", ""),
    "delay_2ms_jitter_1ms": ("netem", "delay 2ms 1ms"),
    "duplicate_5pct": ("netem", "duplicate 5%"),
    "reorder_25pct": ("netem", "delay 1ms reorder 25% 50%"),
    "sensor1_lost_10": ("window", "0x181 300 10"),  # joint 1's SENSOR dropped for SYNC 300..309
    # The same, and joint 1's EMCY lost with it (as in the bursts): the safe
    # state read from its torque-off COMMANDs alone.
    "sensor1_lost_10_emcy": ("window", "0x181 300 10 0x081"),
    # Joint 1's sensor frozen with a valid alive counter for SYNC 300..399
    # (mrm-sim's injection: netem cannot rewrite a payload and its CRC), then NMT recovery.
    "sensor1_frozen": ("sim", "--inject-joint 1 --inject-kind frozen --inject-from 300 --inject-cycles 100"),
    # One SENSOR frame of joint 1 with its position 0.05 rad off and a valid CRC
    # (corrupted before the CRC, or a collision): only plausibility can see it.
    "sensor1_payload": ("sim", "--inject-joint 1 --inject-kind payload --inject-from 300 --inject-cycles 1"),
    # Joint 1's COMMAND at SYNC 300 as the amplifier takes it, torque bit 14
    # flipped (0.33 Nm), CRC valid: the amplifier's plausibility check.
    "cmd1_payload": ("amp", "--inject-joint 1 --inject-kind command-payload --inject-from 300 "
                            "--inject-cycles 1"),
    # cangen: random payloads every 5 ms on joint 1's COMMAND id, then its SENSOR id.
    "babble_cmd1": ("babble", "-I 201 -L 5 -D r -g 5"),
    "babble_sensor1": ("babble", "-I 181 -L 8 -D r -g 5"),
    # The same babblers from before the master's first SYNC (through boot-up
    # and the NMT start sequence) for 200 cycles.
    "babble_cmd1_sync0": ("babble0", "-I 201 -L 5 -D r -g 5"),
    "babble_sensor1_sync0": ("babble0", "-I 181 -L 8 -D r -g 5"),
    # The run's last SYNC lost, then joint 2's last COMMAND (a tc filter on
    # the frame's bytes): the run ends when the master does, not 30 s later.
    "last_sync_lost": ("last", "sync"),
    "last_cmd2_lost": ("last", "cmd2"),
    # vcan0 down for 0.5 s at SYNC 300, then up.
    "link_down": ("linkdown", "0.5"),
    # Bus-off for 10 SYNCs from SYNC 300 (the driver's error frames), then NMT.
    "bus_off": ("busoff", "10"),
    "clean_3": ("clean", ""),
}
