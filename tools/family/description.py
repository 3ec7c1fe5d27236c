# SPDX-License-Identifier: Apache-2.0
"""The family's description (config/family/family.yaml) read: its YAML, the
checks every key takes, the module types and friction profiles it declares."""
import yaml

PHYSICAL_KEYS = ["link_mass_kg", "link_length_m", "link_com_m", "link_inertia_kgm2",
                 "rotor_inertia_kgm2", "gear_ratio"]
CONTROLLER_KEYS = ["bf_hat_nms_per_rad", "fc_hat_nm", "fs_hat_nm", "ftau_hat_s2_per_rad2"]
# true friction key <- the controller estimate it is compared with
FRICTION_OF_ESTIMATE = [("bf_nms_per_rad", "bf_hat_nms_per_rad"), ("fc_nm", "fc_hat_nm"),
                        ("fs_nm", "fs_hat_nm"), ("ftau_s2_per_rad2", "ftau_hat_s2_per_rad2")]
FRICTION_KEPT = ["fq_amplitude_nm", "fq_wavenumber", "stiction_v_rad_s"]  # from the template


class FamilyError(Exception):
    """A bad description or an infeasible member: the message names file and key."""


def num(v, where):
    """A YAML number (PyYAML reads 1.0e4, without an exponent sign, as a string)."""
    if isinstance(v, bool):
        raise FamilyError(f"{where}: expected a number, got {v!r}")
    if isinstance(v, (int, float)):
        return float(v)
    try:
        return float(v)
    except (TypeError, ValueError):
        raise FamilyError(f"{where}: expected a number, got {v!r}") from None


def need(mapping, key, where):
    if not isinstance(mapping, dict) or key not in mapping:
        raise FamilyError(f"{where}: missing key '{key}'")
    return mapping[key]


def only(mapping, keys, where):
    for k in mapping:
        if k not in keys:
            raise FamilyError(f"{where}.{k}: unknown key (expected one of {', '.join(keys)})")


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return yaml.safe_load(f)
    except OSError as e:
        raise FamilyError(f"{path}: cannot open: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise FamilyError(f"{path}: not YAML: {e}") from None


def tau_max_nm(conditions, path):
    """The smallest tau_max_nm of any condition (common, or a condition's own)."""
    common = need(conditions, "common", path)
    values = []
    if "tau_max_nm" in common:
        values.append(num(common["tau_max_nm"], f"{path}: common.tau_max_nm"))
    for name, c in need(conditions, "conditions", path).items():
        if isinstance(c, dict) and "tau_max_nm" in c:
            values.append(num(c["tau_max_nm"], f"{path}: conditions.{name}.tau_max_nm"))
    if not values:
        raise FamilyError(f"{path}: no tau_max_nm in common or any condition")
    return min(values)


def module_types(desc, template, fpath, tpath):
    out = {}
    tjoints = need(template, "joints", tpath)
    for name, m in need(desc, "modules", fpath).items():
        where = f"{fpath}: modules.{name}"
        if not isinstance(m, dict):
            raise FamilyError(f"{where}: expected a map")
        if "from_template_joint" in m:
            only(m, ["from_template_joint"], where)
            i = int(num(m["from_template_joint"], f"{where}.from_template_joint"))
            if not 1 <= i <= len(tjoints):
                raise FamilyError(f"{where}.from_template_joint: {i}: {tpath} has "
                                  f"{len(tjoints)} joints")
            src, swhere = tjoints[i - 1], f"{tpath}: joints[{i - 1}]"
        else:
            only(m, PHYSICAL_KEYS + ["controller"], where)
            src, swhere = m, where
        t = {k: num(need(src, k, swhere), f"{swhere}.{k}") for k in PHYSICAL_KEYS}
        ctl = need(src, "controller", swhere)
        only(ctl, CONTROLLER_KEYS, f"{swhere}.controller")
        t["controller"] = {k: num(need(ctl, k, f"{swhere}.controller"), f"{swhere}.controller.{k}")
                           for k in CONTROLLER_KEYS}
        out[name] = t
    return out


def friction_profiles(desc, template, fpath, tpath):
    tjoints = need(template, "joints", tpath)
    kept_src = need(tjoints[0], "true_friction", f"{tpath}: joints[0]")
    kept = {k: num(need(kept_src, k, f"{tpath}: joints[0].true_friction"), k) for k in FRICTION_KEPT}
    out = {}
    for name, p in need(desc, "friction", fpath).items():
        where = f"{fpath}: friction.{name}"
        if not isinstance(p, dict) or len(p) != 1 or not ({"from_template_joint", "scale"} & set(p)):
            raise FamilyError(f"{where}: expected {{from_template_joint: N}} or {{scale: S}}")
        if "from_template_joint" in p:
            i = int(num(p["from_template_joint"], f"{where}.from_template_joint"))
            if not 1 <= i <= len(tjoints):
                raise FamilyError(f"{where}.from_template_joint: {i}: {tpath} has "
                                  f"{len(tjoints)} joints")
            src = need(tjoints[i - 1], "true_friction", f"{tpath}: joints[{i - 1}]")
            values = {k: num(src[k], k) for k, _ in FRICTION_OF_ESTIMATE}
            out[name] = lambda ctl, values=values: dict(values, **kept)
        else:
            s = num(p["scale"], f"{where}.scale")
            if not 0.5 - 1e-9 <= s <= 1.6 + 1e-9:
                raise FamilyError(f"{where}.scale: {s}: the family's true friction spans 0.5 "
                                  "to 1.6 times the estimates (a harmonic drive, cold to warm)")
            out[name] = lambda ctl, s=s: dict({k: s * ctl[e] for k, e in FRICTION_OF_ESTIMATE},
                                              **kept)
    return out

AXES = ("parallel", "perpendicular")


def instance(spec, types, where):
    """One module of a member: a type, or a scaled variant of one."""
    if isinstance(spec, str):
        spec = {"type": spec}
    if not isinstance(spec, dict):
        raise FamilyError(f"{where}: expected a module type name or {{type: ...}}")
    only(spec, ["type", "mass_kg", "length_m", "axis"], where)
    name = need(spec, "type", where)
    if name not in types:
        raise FamilyError(f"{where}.type: '{name}' is not a module type ({', '.join(types)})")
    axis = spec.get("axis", "parallel")
    if axis not in AXES:
        raise FamilyError(f"{where}.axis: '{axis}' is not one of {', '.join(AXES)} (the bench "
                          "files' joints[].axis, relative to the previous joint)")
    t = dict(types[name])
    t["controller"] = dict(t["controller"])
    mass_scale = num(spec["mass_kg"], f"{where}.mass_kg") / t["link_mass_kg"] \
        if "mass_kg" in spec else 1.0
    length_scale = num(spec["length_m"], f"{where}.length_m") / t["link_length_m"] \
        if "length_m" in spec else 1.0
    t["link_mass_kg"] *= mass_scale
    t["link_length_m"] *= length_scale
    t["link_com_m"] *= length_scale
    t["link_inertia_kgm2"] *= mass_scale * length_scale ** 2
    t["type"] = name
    t["axis"] = axis
    return t
