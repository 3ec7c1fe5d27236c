#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""make_summary.py OUT CASE: a minimal summary.json as mrm-lab sweep writes it
(two benches, one situation, adrc and baseline-sgn) with one criterion of
the module family's broken by CASE: ok | osc | ratio | tv | max_e | reference | tv_reference ((b2) and (d)) | no_sgn, or
baseline-sgn faulted: void (no other baseline) | void_sat (baseline-sat ran, no fault) |
void_sat_fault (baseline-sat faulted too) | void_sat_tv (baseline-sat's torque TV low) |
void_before (both faulted; the sweep's reruns before the fault: ADRC and baseline-sgn) |
void_before_tv (the same, baseline-sgn's TV low over the window) |
void_long (both faulted, baseline-sat after 10.5 s, no rerun) | left_out (ok, and a member
'gone' the sweep left out)."""
import json
import sys


def joint(j, quiet, tv, max_e, osc):
    return {"joint": j, "max_abs_vel_err_quiet_rad_s": quiet, "torque_tv_nm_s": tv,
            "max_abs_pos_err_rad": max_e, "osc_rms_rad_s": osc, "osc_window_s": 10.0,
            "osc_quiet_rms_rad_s": osc, "p99_abs_vel_err_rad_s": quiet / 2,
            "saturation_fraction": 0.0}


def run(bench, ctl, joints, faults=0, first_fault_s=0.2):
    return {"bench": bench, "situation": "sadness", "controller": ctl, "ok": True, "error": "",
            "faults": faults, "warnings": ["joint 1: 1 fault(s)"] if faults else [],
            "first_fault_s": first_fault_s if faults else None, "joints": joints}


def main():
    out, case = sys.argv[1], sys.argv[2]
    # ADRC: 4e-3 quiet, 0.8 Nm/s TV, 3e-4 rad, 1e-3 rad/s osc; baseline-sgn 10x worse.
    a = {"quiet": 4e-3, "tv": 0.8, "max_e": 3e-4, "osc": 1e-3}
    if case == "osc":
        a["osc"] = 5e-3
    if case == "ratio":
        a["quiet"] = 2e-2  # sgn/adrc = 1.5 (and (d): 2e-2 > 2 x 4e-3)
    if case in ("tv", "tv_reference"):
        a["tv"] = 5.0  # sgn/adrc = 2: (b2) alone fails, excess 1.5
    if case == "tv_reference":
        a["quiet"] = 9e-3  # and (d), ADRC's own
    if case == "max_e":
        a["max_e"] = 5e-3
    if case == "reference":
        a["quiet"] = 9e-3  # > 2 x the reference's 4e-3, ratio still 3.3
    s = {"benches": [{"name": "ref", "path": "ref.yaml", "joints": 1, "reference": True},
                     {"name": "arm", "path": "arm.yaml", "joints": 1, "reference": False}],
         "situations": ["sadness"], "controllers": ["adrc", "baseline-sgn"], "ratios": [],
         "settle_s": 5.0, "runs": [
             run("ref", "adrc", [joint(1, 4e-3, 0.8, 3e-4, 1e-3)]),
             run("ref", "baseline-sgn", [joint(1, 3e-2, 10.0, 1e-3, 1e-2)]),
             run("arm", "adrc", [joint(1, a["quiet"], a["tv"], a["max_e"], a["osc"])]),
         ]}
    void = case.startswith("void")
    if case != "no_sgn":
        s["runs"].append(run("arm", "baseline-sgn", [joint(1, 3e-2, 10.0, 1e-3, 1e-2)],
                             faults=1 if void else 0))
    if case.startswith("void_before"):
        s["runs"].append(run("arm", "baseline-sat", [joint(1, 3e-2, 10.0, 1e-3, 1e-2)], faults=1))
        tv = 1.6 if case == "void_before_tv" else 10.0
        s["before_fault"] = [dict(run("arm", "adrc", [joint(1, 4e-3, 0.8, 3e-4, 1e-3)]), window_s=29.99),
                             dict(run("arm", "baseline-sgn", [joint(1, 2e-2, tv, 8e-4, 1e-2)]),
                                  window_s=29.99)]
    elif case == "void_long":
        s["runs"].append(run("arm", "baseline-sat", [joint(1, 3e-2, 10.0, 1e-3, 1e-2)], faults=1,
                             first_fault_s=10.5))
    elif void and case != "void":
        tv = 1.6 if case == "void_sat_tv" else 10.0  # sat/adrc torque TV 2 (excess 1.5) or 12.5
        s["controllers"].append("baseline-sat")
        s["runs"].append(run("arm", "baseline-sat", [joint(1, 2e-2, tv, 8e-4, 1e-2)],
                             faults=1 if case == "void_sat_fault" else 0, first_fault_s=0.3))
    if case == "left_out":
        s["left_out"] = [{"bench": "gone", "reason": "open: a claim not met"}]
    with open(out, "w", encoding="utf-8") as f:
        json.dump(s, f)


if __name__ == "__main__":
    main()
