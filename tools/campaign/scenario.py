"""A run's truth: the nominal scenario file (sim/scenarios/README.md) with one run's dispersed
inputs (tools/campaign/spec.py) applied, written as scenario text for adcs-sil / adcs-plant,
whose parser then validates it (a dispersed value it refuses makes the run "invalid", with the
parser's message naming the key).

Conventions (fsw/README.md, sim/include/sim/quat.h): quaternions scalar first; A(q) of Wisniewski eq.
(3.32) is a frame transformation, v_s = A(q_sr) v_r; v_b = A(q_bp) v_p.
"""
import datetime as dt
import os
import sys

import numpy as np

from adcs_campaign.spec import ROOT, SpecError

# the one reader of scenario files (hil/py/scenario_file.py): parse, values
sys.path.insert(0, os.path.join(ROOT, "hil", "py"))
from scenario_file import parse, values  # noqa: E402,F401


def nums(v):
    return [float(x) for x in v.split()]


def fmt(xs):
    return " ".join(repr(float(x)) for x in xs)


def dcm(q):
    """A(q) of Wisniewski eq. (3.32): (q0^2 - |q|^2) E + 2 q q^T + 2 q0 S(q), S(v) w = w x v."""
    q0, q1, q2, q3 = q
    return np.array([
        [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)],
        [2 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 + q0 * q1)],
        [2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3]])


def quat_from_dcm(a):
    """The unit q with A(q) = a (Shepperd's method: the largest of q0..q3 first), q0 >= 0."""
    t = np.trace(a)
    cand = [1 + t, 1 + 2 * a[0, 0] - t, 1 + 2 * a[1, 1] - t, 1 + 2 * a[2, 2] - t]
    k = int(np.argmax(cand))
    q = np.zeros(4)
    q[k] = 0.5 * np.sqrt(cand[k])
    f = 0.25 / q[k]
    if k == 0:
        q[1], q[2], q[3] = (a[1, 2] - a[2, 1]) * f, (a[2, 0] - a[0, 2]) * f, (a[0, 1] - a[1, 0]) * f
    elif k == 1:
        q[0], q[2], q[3] = (a[1, 2] - a[2, 1]) * f, (a[0, 1] + a[1, 0]) * f, (a[2, 0] + a[0, 2]) * f
    elif k == 2:
        q[0], q[1], q[3] = (a[2, 0] - a[0, 2]) * f, (a[0, 1] + a[1, 0]) * f, (a[1, 2] + a[2, 1]) * f
    else:
        q[0], q[1], q[2] = (a[0, 1] - a[1, 0]) * f, (a[2, 0] + a[0, 2]) * f, (a[1, 2] + a[2, 1]) * f
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def principal(j_p):
    """The principal moments and axes of a tensor j_p given in the nominal principal frame p:
    (moments, E) with j_p = E diag(moments) E^T, E a rotation (v_p = E v_p'), each new axis
    the one nearest to the nominal axis of the same index (so moments keep their order)."""
    w, v = np.linalg.eigh(j_p)
    best, perm = -1.0, None
    for p in ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)):
        s = sum(abs(v[i, p[i]]) for i in range(3))
        if s > best:
            best, perm = s, p
    e = v[:, perm].copy()
    mom = w[list(perm)]
    for i in range(3):
        if e[i, i] < 0:
            e[:, i] = -e[:, i]
    if np.linalg.det(e) < 0:
        k = int(np.argmin([abs(e[i, i]) for i in range(3)]))
        e[:, k] = -e[:, k]
    return mom, e


def needs(spec, nominal_text):
    """SpecError for a dispersion the nominal scenario cannot take (naming the dispersion)."""
    d = values(parse(nominal_text))
    env = "env_kp" in d
    for name in spec["dispersions"]:
        where = f"dispersions.{name}"
        if name in ("f107_sfu", "kp") and not env:
            raise SpecError(where, "the scenario has no environment block (orbit_drag, torque_residual, "
                                   "torque_aero and torque_srp all off)")
        if name == "residual_dipole_Am2" and d.get("torque_residual") != "on":
            raise SpecError(where, "the scenario has torque_residual off")
        if name == "com_offset_m" and not d.get("plate"):
            raise SpecError(where, "the scenario has no plates (torque_aero and torque_srp off): "
                                   "a centre-of-mass offset moves nothing")


def truth(nominal_text, inputs, sim_seed):
    """The scenario text of one run: nominal_text with inputs applied, seed = sim_seed, and the
    board keys appended."""
    lines = parse(nominal_text)
    d = values(lines)
    new = {"seed": str(int(sim_seed))}
    boards = {}
    if "inertia_rel" in inputs or "inertia_products_kgm2" in inputs:
        mom = np.array(nums(d["inertia_p_kgm2"]))
        mom = mom * (1.0 + np.array(inputs.get("inertia_rel", [0.0, 0.0, 0.0])))
        j = np.diag(mom)
        pxy, pxz, pyz = inputs.get("inertia_products_kgm2", [0.0, 0.0, 0.0])
        j[0, 1] = j[1, 0] = pxy
        j[0, 2] = j[2, 0] = pxz
        j[1, 2] = j[2, 1] = pyz
        mom2, e = principal(j)
        # v_b = A(q_bp) v_p = A(q_bp) E v_p': A(q_bp') = A(q_bp) E
        q_bp = quat_from_dcm(dcm(nums(d["q_bp"])) @ e)
        new["inertia_p_kgm2"] = fmt(mom2)
        new["q_bp"] = fmt(q_bp)
    if "com_offset_m" in inputs:
        off = np.array(inputs["com_offset_m"])
        plates = []
        for p in d["plate"]:
            x = nums(p)
            x[4:7] = list(np.array(x[4:7]) - off)
            plates.append(fmt(x))
        new["plate"] = plates
    if "residual_dipole_Am2" in inputs:
        new["residual_dipole_b_Am2"] = fmt(inputs["residual_dipole_Am2"])
    if "attitude" in inputs:
        new["att_q_po"] = fmt(inputs["attitude"])
    if "rate_deg_s" in inputs:
        r = inputs["rate_deg_s"]
        new["att_w_po_p_rad_s"] = fmt(np.array(r["axis"]) * np.radians(r["magnitude"]))
    if "epoch_offset_days" in inputs:
        t = dt.datetime.strptime(d["epoch_utc"].rstrip("Z")[:19], "%Y-%m-%dT%H:%M:%S")
        t += dt.timedelta(seconds=round(inputs["epoch_offset_days"] * 86400.0))
        new["epoch_utc"] = t.strftime("%Y-%m-%dT%H:%M:%SZ")
    if "f107_sfu" in inputs:
        new["env_f107_sfu"] = new["env_f107a_sfu"] = repr(inputs["f107_sfu"])
    if "kp" in inputs:
        new["env_kp"] = repr(inputs["kp"])
    for k in ("mag_bias_nT", "gyro_bias_rad_s", "mtq_scale"):
        if k in inputs:
            boards[k] = fmt(inputs[k])
    for k in ("mag_noise_nT", "gyro_arw_rad_sqrt_s"):
        if k in inputs:
            boards[k] = repr(inputs[k])
    for k in ("mag_misalign_deg", "gyro_misalign_deg", "mtq_misalign_deg"):
        if k in inputs:
            boards[k] = fmt(np.array(inputs[k]["axis"]) * inputs[k]["angle"])
    if "css_scale" in inputs:
        boards["css_scale"] = fmt(inputs["css_scale"])
    if "css_misalign_deg" in inputs:
        # six rotation vectors on one line (the scenario's values are shorter than 256
        # characters: each component to 1e-9 deg)
        boards["css_misalign_deg"] = " ".join(
            f"{x:.9f}" for a in inputs["css_misalign_deg"] for x in np.array(a["axis"]) * a["angle"])
    present = set(d)
    new.update({k: v for k, v in boards.items() if k in present})
    boards = {k: v for k, v in boards.items() if k not in present}
    out, plate_i = [], 0
    for k, v in lines:
        if k is None:
            out.append(v)
        elif k == "plate" and "plate" in new:
            out.append(f"plate = {new['plate'][plate_i]}")
            plate_i += 1
        elif k in new:
            out.append(f"{k} = {new[k]}")
        else:
            out.append(f"{k} = {v}")
    if boards:
        out.append("# board keys of this run (tools/campaign)")
        out += [f"{k} = {v}" for k, v in boards.items()]
    return "\n".join(out) + "\n"
