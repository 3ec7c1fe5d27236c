#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The Cortex-M7 image's figures (firmware/mcu/README.md) under stated budgets.

  check_budgets.py SRC MCU_BUILD

Reads what mcu.replay left in MCU_BUILD (replay.out: the image's output in
QEMU; stack_depth.out: firmware/mcu/stack_depth.py's worst depths; the sizes
image and its map) and fails (exit 1) naming each figure over its budget.
Each budget sits about 10 % above the figure measured when it was set (the
comment beside it): room for a changed law, not for a doubled one. The
instruction counts are QEMU's -icount (deterministic; 40 instructions per
tick of each module call's timing, the resolution), the stack from GCC's
call graph, flash and RAM from the link: none of them is noisy, so a figure
over its budget is a change in the code, to justify or undo.
"""
import re
import subprocess
import sys

# name: (budget, unit, measured when set). Flash and RAM grew with the
# elastic-joint path, the friction-scale observer, the MOTOR frame, the
# duplicate-id watch and the identification mode, whose excitation schedule
# (122 segments of 48 B) is most of the RAM of one JointModule.
FLASH_FIRMWARE = "flash of the firmware (mrm_control + mrm_module + mrm_protocol + mrm_interaction)"
FLASH_AUTH = "flash of the authentication (mrm_auth, with mbedTLS AES and CMAC)"
BUDGETS = {
    # Raised from 900 (816 when set) for the authenticated bus: frames
    # checked and signed below hrt_handle_frame (Session, CMAC, mbedTLS's
    # AES: firmware/auth), 952 B measured.
    "stack of the control path (call graph)": (1050, "B", 952),
    "stack of the whole replay image (painted)": (1800, "B", 1648),
    # Raised from 29000 (26425 when set) for the contact monitor and yielding
    # (firmware/interaction, now counted: 3060 B) and the joint's side of the
    # authenticated bus (session, signing, the refusal window) in
    # mrm_module.
    FLASH_FIRMWARE: (34000, "B", 32695),
    # mbedTLS's AES and CMAC (compiled from Debian's source package) with
    # firmware/auth's session: only what an authenticated bus links.
    FLASH_AUTH: (16500, "B", 15762),
    # Raised from 10200 (9216 when set) for the contact monitor's state
    # (two residual channels with their quiet-peak envelopes, the episode)
    # and the authenticated session: 10240 B measured.
    "RAM of one JointModule (g_module_storage)": (10400, "B", 10240),
    "ADRC instructions per cycle, median (worst run)": (2820, "", 2560),
    "ADRC instructions per cycle, max": (4140, "", 3760),
    "baseline instructions per cycle, median (worst run)": (2380, "", 2160),
    "baseline instructions per cycle, max": (3300, "", 3000),
    "instructions per cycle, mean over every run": (2520, "", 2288),
}


def figures(src, mcu):
    """{name: value} from the replay's files; a figure not found is an error."""
    f = {}
    replay = open(f"{mcu}/replay.out").read()
    depths = [int(m) for m in re.findall(r"^ *(\d+) bytes ", open(f"{mcu}/stack_depth.out").read(),
                                         re.M)]
    if depths:
        f["stack of the control path (call graph)"] = max(depths)
    m = re.search(r"deepest stack (\d+) bytes", replay)
    if m:
        f["stack of the whole replay image (painted)"] = int(m.group(1))
    sizes = subprocess.run([sys.executable, f"{src}/firmware/mcu/map_sizes.py",
                            f"{mcu}/firmware/mcu/mrm-mcu-sizes.map"], capture_output=True,
                           text=True, check=True).stdout
    flash = sizes.split("RAM")[0]
    libs = {lib: int(n) for n, lib in re.findall(r"^ +(\d+) +(mrm_\w+)$", flash, re.M)}
    firmware = ("mrm_control", "mrm_module", "mrm_protocol", "mrm_interaction")
    if set(firmware) <= libs.keys():
        f[FLASH_FIRMWARE] = sum(libs[lib] for lib in firmware)
    if "mrm_auth" in libs:
        f[FLASH_AUTH] = libs["mrm_auth"]
    nm = subprocess.run(["arm-none-eabi-nm", "-S", "-C", f"{mcu}/mrm-mcu-sizes.elf"],
                        capture_output=True, text=True, check=True).stdout
    m = re.search(r"^[0-9a-f]+ ([0-9a-f]+) \w .*g_module_storage$", nm, re.M)
    if m:
        f["RAM of one JointModule (g_module_storage)"] = int(m.group(1), 16)
    runs = re.findall(r"^run \d+ \S+ joint \d+ (\S+): .* median (\d+) max (\d+)$", replay, re.M)
    for law, key in (("adrc", "ADRC"), ("baseline", "baseline")):
        mine = [(int(med), int(mx)) for c, med, mx in runs if c.startswith(law)]
        if mine:
            f[f"{key} instructions per cycle, median (worst run)"] = max(med for med, _ in mine)
            f[f"{key} instructions per cycle, max"] = max(mx for _, mx in mine)
    m = re.search(r"instructions per control cycle, mean (\d+)", replay)
    if m:
        f["instructions per cycle, mean over every run"] = int(m.group(1))
    return f


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    try:
        got = figures(sys.argv[1], sys.argv[2])
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_budgets: {e} (run mcu.replay first)", file=sys.stderr)
        return 2
    bad = 0
    for name, (budget, unit, measured) in BUDGETS.items():
        v = got.get(name)
        ok = v is not None and v <= budget
        bad += not ok
        shown = "not found" if v is None else f"{v} {unit}".strip()
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {shown} (budget {budget} {unit}, "
              f"{measured} when set)".replace(" ,", ","))
    print("FAIL" if bad else "PASS")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
