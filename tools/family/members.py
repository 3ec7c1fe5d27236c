# SPDX-License-Identifier: Apache-2.0
"""One member's bench data from the description, refused (FamilyError) when
it is not physically feasible; generate() makes every member's file."""
import os

from family.description import (FamilyError, friction_profiles, instance, load, module_types,
                                need, num, only, tau_max_nm)
from family.render import render

# RK4 is stable on a real negative eigenvalue lambda for |lambda| dt <= 2.785.
RK4_REAL_LIMIT = 2.785
# The spring sensor under ROS2: tests/sim_bus/spring_rosenbrock_test.cc holds 4
# steps a period to RK4 at a fine step over 2e3-5e4 Nm/rad, damping 0.02-0.2.
SPRING_MIN_SUBSTEPS = 4
INTEGRATORS = ("rk4", "rosenbrock2")
# A spring sensor's declaration: the range the elastic loop analysis spans and
# the Rosenbrock step is checked over (docs/loop-analysis.md, the elastic joint).
SPRING_STIFFNESS = (2e3, 5e4)
SPRING_DAMPING = (0.02, 0.2)
POSITION_SENSORS = ("link", "motor", "both")


def sensor_spec(m, template, where):
    """The member's torque sensor: 'rigid', 'spring' (the template's spring),
    or {model: spring, stiffness_nm_per_rad, damping_ratio, position_sensors}."""
    spec = m.get("sensor", "rigid")
    if isinstance(spec, str):
        spec = {"model": spec}
    if not isinstance(spec, dict):
        raise FamilyError(f"{where}.sensor: expected rigid, spring or a map")
    only(spec, ["model", "stiffness_nm_per_rad", "damping_ratio", "position_sensors"],
         f"{where}.sensor")
    model = need(spec, "model", f"{where}.sensor")
    if model != "spring":
        if len(spec) > 1:
            raise FamilyError(f"{where}.sensor: a '{model}' sensor has no declaration keys")
        return {"model": model}
    plant = template["plant"]
    out = {"model": "spring",
           "stiffness": num(spec.get("stiffness_nm_per_rad", plant["spring_stiffness_nm_per_rad"]),
                            f"{where}.sensor.stiffness_nm_per_rad"),
           "damping": num(spec.get("damping_ratio", plant["spring_damping_ratio"]),
                          f"{where}.sensor.damping_ratio"),
           "position_sensors": spec.get("position_sensors", "link")}
    # Written as given (the template's 1.0e4 stays 1.0e4: a string to PyYAML).
    out["stiffness_text"] = spec.get("stiffness_nm_per_rad", plant["spring_stiffness_nm_per_rad"])
    out["damping_text"] = spec.get("damping_ratio", plant["spring_damping_ratio"])
    for key, (lo, hi) in (("stiffness", SPRING_STIFFNESS), ("damping", SPRING_DAMPING)):
        if not lo <= out[key] <= hi:
            raise FamilyError(f"{where}.sensor: {key} {out[key]:g} outside the family's "
                              f"{lo:g} to {hi:g}")
    if out["position_sensors"] not in POSITION_SENSORS:
        raise FamilyError(f"{where}.sensor.position_sensors: '{out['position_sensors']}' is not "
                          f"one of {', '.join(POSITION_SENSORS)}")
    return out


def drift_spec(m, where):
    """The member's friction drift: {scale_start, scale_end, ramp_s} or None."""
    d = m.get("friction_drift")
    if d is None:
        return None
    if not isinstance(d, dict):
        raise FamilyError(f"{where}.friction_drift: expected a map")
    only(d, ["scale_start", "scale_end", "ramp_s"], f"{where}.friction_drift")
    out = {k: num(need(d, k, f"{where}.friction_drift"), f"{where}.friction_drift.{k}")
           for k in ("scale_start", "scale_end", "ramp_s")}
    for k in ("scale_start", "scale_end"):
        if not 0.5 - 1e-9 <= out[k] <= 1.6 + 1e-9:
            raise FamilyError(f"{where}.friction_drift.{k}: {out[k]:g}: the family's true "
                              "friction spans 0.5 to 1.6 times the estimates")
    if out["ramp_s"] <= 0.0:
        raise FamilyError(f"{where}.friction_drift.ramp_s: {out['ramp_s']:g}: must be > 0")
    return out


def gravity_motor_nm(joints, g):
    """Static gravity torque at each motor, arm stretched horizontally."""
    out = []
    for i in range(len(joints)):
        arm, link_side = 0.0, 0.0
        for k in range(i, len(joints)):
            link_side += joints[k]["link_mass_kg"] * (arm + joints[k]["link_com_m"])
            arm += joints[k]["link_length_m"]
        out.append(g * link_side / joints[i]["gear_ratio"])
    return out


def stiction_step(j, period_s, substeps):
    """|lambda| dt of the friction's stiction zone on the rotor alone (no link
    inertia: an upper bound), where sgn(v) is tanh(v / stiction_v)."""
    f = j["true_friction"]
    slope = f["bf_nms_per_rad"] + (f["fc_nm"] + f["fs_nm"]) / f["stiction_v_rad_s"]
    inertia = j["rotor_inertia_kgm2"] * j["gear_ratio"] ** 2
    return j["gear_ratio"] * slope / inertia * period_s / substeps


def build_member(m, ctx, index):
    where = f"{ctx['fpath']}: members[{index}]"
    if not isinstance(m, dict):
        raise FamilyError(f"{where}: expected a map")
    only(m, ["name", "about", "modules", "mass_scale", "friction", "disturbance", "sensor",
             "friction_drift"], where)
    name = need(m, "name", where)
    where = f"{ctx['fpath']}: members[{index}] ({name})"
    mods = need(m, "modules", where)
    if not isinstance(mods, list) or not 2 <= len(mods) <= 7:
        raise FamilyError(f"{where}.modules: expected a list of 2 to 7 modules")
    if len(mods) > len(ctx["traj_of"]):
        raise FamilyError(f"{where}.modules: trajectory_of_joint/_scale cover "
                          f"{len(ctx['traj_of'])} joints")
    mass_scale = num(m.get("mass_scale", 1.0), f"{where}.mass_scale")
    if not 0.6 - 1e-9 <= mass_scale <= 1.6 + 1e-9:
        raise FamilyError(f"{where}.mass_scale: {mass_scale}: the family spans 0.6 to 1.6")
    fric = m.get("friction", "bench")
    fric = fric if isinstance(fric, list) else [fric] * len(mods)
    if len(fric) != len(mods):
        raise FamilyError(f"{where}.friction: {len(fric)} profiles for {len(mods)} modules")
    disturbance = m.get("disturbance", "A")
    if disturbance not in ("A", "B"):
        raise FamilyError(f"{where}.disturbance: '{disturbance}' is not A or B")
    spring = sensor_spec(m, ctx["template"], where)
    sensor = spring["model"]
    drift = drift_spec(m, where)
    if sensor not in ctx["substeps"]:
        raise FamilyError(f"{where}.sensor: '{sensor}' is not one of {', '.join(ctx['substeps'])}")
    substeps = ctx["substeps"][sensor]
    integrator = ctx["integrator"][sensor]
    joints = []
    for i, spec in enumerate(mods):
        j = instance(spec, ctx["types"], f"{where}.modules[{i}]")
        j["link_mass_kg"] *= mass_scale
        j["link_inertia_kgm2"] *= mass_scale
        if fric[i] not in ctx["friction"]:
            raise FamilyError(f"{where}.friction: '{fric[i]}' is not a friction profile "
                              f"({', '.join(ctx['friction'])})")
        j["friction_profile"] = fric[i]
        j["true_friction"] = ctx["friction"][fric[i]](j["controller"])
        # B: the human-contact torque enters the motor equation; 1/gamma is
        # the link-equivalent scale (Table 2's link torque through the gear).
        j["disturbance_gain"] = 1.0 if disturbance == "A" else 1.0 / j["gear_ratio"]
        j["trajectory_of_joint"] = ctx["traj_of"][i]
        j["trajectory_scale"] = ctx["traj_scale"][i]
        joints.append(j)
    gravity = gravity_motor_nm(joints, ctx["gravity"])
    limit = ctx["gravity_frac"] * ctx["tau_max"]
    for i, gm in enumerate(gravity):
        if gm > limit:
            raise FamilyError(
                f"{where}: joint {i + 1}: static gravity torque {gm * joints[i]['gear_ratio']:.3g} "
                f"Nm at the link = {gm:.3g} Nm at the motor, arm stretched horizontally, exceeds "
                f"{ctx['gravity_frac']:g} x tau_max {ctx['tau_max']:g} Nm = {limit:.3g} Nm: "
                "shorten or lighten the outer links")
    if sensor == "spring" and (integrator != "rosenbrock2" or substeps < SPRING_MIN_SUBSTEPS):
        raise FamilyError(f"{ctx['fpath']}: the spring sensor needs integrator.spring: "
                          f"rosenbrock2 and substeps_per_cycle.spring >= {SPRING_MIN_SUBSTEPS} "
                          f"(has {integrator}, {substeps})")
    for i, j in enumerate(joints):
        step = stiction_step(j, ctx["period"], substeps)
        if integrator == "rk4" and step > RK4_REAL_LIMIT:
            raise FamilyError(f"{where}: joint {i + 1}: RK4 step too long for the stiction zone: "
                              f"|lambda| dt = {step:.2f} > {RK4_REAL_LIMIT}: raise "
                              f"substeps_per_cycle.{sensor}")
    return {"name": name, "about": m.get("about", ""), "joints": joints, "sensor": sensor,
            "substeps": substeps, "integrator": integrator, "disturbance": disturbance, "mass_scale": mass_scale,
            "spring": spring, "drift": drift, "gravity": gravity, "gravity_limit": limit}


def generate(fpath):
    """{file name: text} of every member."""
    desc = load(fpath)
    if not isinstance(desc, dict):
        raise FamilyError(f"{fpath}: expected a map")
    only(desc, ["template", "conditions_file", "situations_file", "gravity_limit_frac",
                "substeps_per_cycle", "integrator", "trajectory_of_joint", "trajectory_scale", "modules",
                "friction", "members"], fpath)
    fdir = os.path.dirname(os.path.abspath(fpath))
    # Relative paths: from the description's folder, which is also where the
    # bench files go (config_loader resolves a bench's files from its folder).
    tpath = os.path.join(fdir, need(desc, "template", fpath))
    template = load(tpath)
    cpath = os.path.join(fdir, need(desc, "conditions_file", fpath))
    conditions = load(cpath)
    if not os.path.exists(os.path.join(fdir, need(desc, "situations_file", fpath))):
        raise FamilyError(f"{fpath}: situations_file: {desc['situations_file']}: no such file")
    substeps = need(desc, "substeps_per_cycle", fpath)
    only(substeps, ["rigid", "spring"], f"{fpath}: substeps_per_cycle")
    integrators = need(desc, "integrator", fpath)
    only(integrators, list(substeps), f"{fpath}: integrator")
    for k in substeps:
        if need(integrators, k, f"{fpath}: integrator") not in INTEGRATORS:
            raise FamilyError(f"{fpath}: integrator.{k}: '{integrators[k]}' is not one of "
                              f"{', '.join(INTEGRATORS)}")
    ctx = {
        "fpath": fpath,
        "template": template,
        "template_rel": desc["template"],
        "conditions_rel": desc["conditions_file"],
        "situations_rel": desc["situations_file"],
        "tau_max": tau_max_nm(conditions, cpath),
        "gravity_frac": num(need(desc, "gravity_limit_frac", fpath), "gravity_limit_frac"),
        "gravity": num(need(need(template, "plant", tpath), "gravity_m_s2", f"{tpath}: plant"),
                       "gravity_m_s2"),
        "period": num(need(need(template, "bench", tpath), "period_s", f"{tpath}: bench"),
                      "period_s"),
        "substeps": {k: int(num(v, f"substeps_per_cycle.{k}")) for k, v in substeps.items()},
        "integrator": {k: integrators[k] for k in substeps},
        "traj_of": [int(num(v, "trajectory_of_joint")) for v in need(desc, "trajectory_of_joint",
                                                                     fpath)],
        "traj_scale": [num(v, "trajectory_scale") for v in need(desc, "trajectory_scale", fpath)],
        "types": module_types(desc, template, fpath, tpath),
        "friction": friction_profiles(desc, template, fpath, tpath),
    }
    out = {}
    for i, m in enumerate(need(desc, "members", fpath)):
        member = build_member(m, ctx, i)
        file = member["name"] + ".yaml"
        if file in out or file == os.path.basename(fpath):
            raise FamilyError(f"{fpath}: members[{i}].name: '{member['name']}' is used twice")
        out[file] = render(member, ctx)
    return out
