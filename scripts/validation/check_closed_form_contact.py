#!/usr/bin/python3
"""Closed forms of ground contact: the half-sine pulse of a linear spring and
the crush depth of an elastic-perfectly plastic spring (docs/model-format.md, "springs").

A 100 kg mass falls at 20 ft/s (6.096 m/s) onto a ground spring along the
ground normal, gravity on, at two time steps. Every reference is computed
here from its formula, with gravity kept exactly (not the small-mg
approximations of README "Worked example").
"""
import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import report  # noqa: E402
from report import plt  # noqa: E402
from runfile import run_model, scratch_dir  # noqa: E402

G = 9.80665
M = 100.0
V = 6.096


def drop_model(spring, curves, dt, t_end):
    return {
        "schema": "openkrash.model/1", "name": "closed-form drop", "units": "SI",
        "run": {"t_end": t_end, "dt": dt, "output_dt": dt, "integrator": "krash"},
        "initial": {"velocity": [0, 0, V], "height": 0.0},
        "masses": [{"id": "m", "mass": M, "inertia": [1, 1, 1], "position": [0, 0, -0.1]}],
        "curves": curves,
        "springs": [dict({"id": "pad", "at": "m", "direction": "ground_normal", "length": 0.1}, **spring)],
    }


def crossing_times(t, x):
    """Times where x changes sign (linear interpolation between rows)."""
    s = np.sign(x)
    k = np.flatnonzero(s[:-1] != s[1:])
    return [t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i]) for i in k]


def speed_at_release(r):
    """Upward speed when the spring force returns to zero after its peak."""
    t, f = r.time, r.spring("pad", "force")
    vz = r.mass("m", "velocity")[:, 2]
    i = int(np.argmax(f))
    j = i + int(np.flatnonzero(f[i:] <= 0)[0])
    w = f[j - 1] / (f[j - 1] - f[j])
    return -(vz[j - 1] + w * (vz[j] - vz[j - 1]))


def linear_pulse(k):
    # x measured down from first contact: m x'' = m g - k x, x(0) = 0, x'(0) = v.
    w = math.sqrt(k / M)
    xs = M * G / k
    amp = math.hypot(xs, V / w)
    t_contact = (math.pi + 2 * math.atan(xs * w / V)) / w
    return {"t_contact": t_contact, "peak_force": k * (xs + amp), "max_crush": xs + amp, "rebound": V}


def plastic_crush(k, fy):
    dmax = (0.5 * M * V * V + fy * fy / (2 * k)) / (fy - M * G)
    return {"max_crush": dmax, "permanent": dmax - fy / k, "peak_force": fy,
            "rebound": math.sqrt(fy * (fy - 2 * M * G) / (k * M))}


def main():
    a = report.args(__doc__.splitlines()[0])
    tmp = scratch_dir("closed_form_contact")
    sec = report.Section("closed_form_contact", "Closed forms: contact pulse and plastic crush")
    sec.text(__doc__.split("\n\n", 1)[1].strip())

    # 1. Linear spring: half-sine pulse.
    k = 1.0e6
    ref = linear_pulse(k)
    sec.heading("Linear spring, k = 1e6 N/m (half-sine pulse)")
    sec.text("Contact time (π + 2 atan(x_s ω / v)) / ω with x_s = m g / k, peak force "
             "k (x_s + √(x_s² + (v/ω)²)), rebound at the impact speed (no damping), read where the force returns to zero. Contact "
             "start and end are interpolated where the crush changes sign between output rows "
             "(every step).")
    tab = sec.table()
    runs = {}
    for dt in (1e-4, 1e-5):
        r = run_model(a.bin, drop_model({"stiffness": k}, {}, dt, 0.06), tmp / f"linear_{dt:g}.h5")
        t, crush = r.time, r.spring("pad", "crush")
        tc = crossing_times(t, crush - 1e-15)
        t_contact = tc[1] - tc[0] if len(tc) >= 2 else float("nan")
        s = r.summary
        tol = 0.01 if dt == 1e-4 else 0.002
        lab = f"dt = {dt:g} s"
        tab.row(f"contact time, {lab}", ref["t_contact"], "formula", t_contact, tol=tol, unit="ms", scale=1e3)
        tab.row(f"peak force, {lab}", ref["peak_force"], "formula", s["springs/pad/peak_force"], tol=tol, unit="kN", scale=1e-3)
        tab.row(f"max crush, {lab}", ref["max_crush"], "formula", s["springs/pad/max_crush"], tol=tol, unit="mm", scale=1e3)
        tab.row(f"rebound speed, {lab}", ref["rebound"], "energy conservation", speed_at_release(r), tol=tol, unit="m/s")
        tab.row(f"energy drift / KE0, {lab}", 0.0, "E_TOT constant", s["energy_drift_max_ratio"], tol=tol, kind="abs")
        runs[dt] = (t, r.spring("pad", "force"), crush)
        r.close()

    # 2. Elastic-perfectly plastic spring.
    kp, fy = 2.0e6, 4.0e4
    ref = plastic_crush(kp, fy)
    sec.heading("Elastic-perfectly plastic spring, k = 2e6 N/m, F_y = 40 kN")
    sec.text("Energy: ½ m v² + m g d_max = F_y d_max − F_y²/2k, so d_max = (½ m v² + F_y²/2k) / "
             "(F_y − m g); permanent crush d_max − F_y/k; elastic rebound "
             "√(F_y (F_y − 2 m g) / (k m)); crush energy kept F_y d_max − F_y²/k. The curve is the "
             "standard `elastic_plastic` (docs/curves.md), unloading at k.")
    tab = sec.table()
    curves = {"epp": {"type": "elastic_plastic", "k": kp, "Fy": fy}}
    pruns = {}
    for dt in (1e-4, 1e-5):
        r = run_model(a.bin, drop_model({"crush": "epp"}, curves, dt, 0.08), tmp / f"plastic_{dt:g}.h5")
        s = r.summary
        tol = 0.01 if dt == 1e-4 else 0.002
        lab = f"dt = {dt:g} s"
        ce_final = r.energy("CE")[-1]
        tab.row(f"max crush, {lab}", ref["max_crush"], "formula", s["springs/pad/max_crush"], tol=tol, unit="mm", scale=1e3)
        tab.row(f"permanent crush, {lab}", ref["permanent"], "formula", s["springs/pad/permanent_crush_final"], tol=tol, unit="mm", scale=1e3)
        tab.row(f"peak force, {lab}", ref["peak_force"], "F_y", s["springs/pad/peak_force"], tol=tol, unit="kN", scale=1e-3)
        tab.row(f"rebound speed, {lab}", ref["rebound"], "formula", speed_at_release(r), tol=tol, unit="m/s")
        tab.row(f"crush energy kept, {lab}", fy * ref["max_crush"] - fy * fy / kp, "formula", ce_final, tol=tol, unit="J")
        tab.row(f"energy drift / KE0, {lab}", 0.0, "E_TOT constant", s["energy_drift_max_ratio"], tol=tol, kind="abs")
        pruns[dt] = (r.time, r.spring("pad", "force"), r.spring("pad", "crush"))
        r.close()

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    for dt, (t, f, c) in runs.items():
        ax[0].plot(t * 1e3, f * 1e-3, lw=1.2 if dt == 1e-5 else 2.5, alpha=0.8, label=f"OpenKRASH dt={dt:g}")
    ref = linear_pulse(k)
    w = math.sqrt(k / M)
    xs = M * G / k
    tt = np.linspace(0, ref["t_contact"], 300)
    ax[0].plot(tt * 1e3, k * (xs - xs * np.cos(w * tt) + V / w * np.sin(w * tt)) * 1e-3, "k--", lw=1, label="closed form")
    ax[0].set(xlabel="time, ms", ylabel="spring force, kN", title="linear spring: half-sine pulse")
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    for dt, (t, f, c) in pruns.items():
        ax[1].plot(c * 1e3, f * 1e-3, lw=1.2 if dt == 1e-5 else 2.5, alpha=0.8, label=f"OpenKRASH dt={dt:g}")
    rp = plastic_crush(kp, fy)
    ax[1].plot([0, fy / kp * 1e3, rp["max_crush"] * 1e3, rp["permanent"] * 1e3],
               [0, fy * 1e-3, fy * 1e-3, 0], "k--", lw=1, label="closed form")
    ax[1].set(xlabel="crush, mm", ylabel="spring force, kN", title="elastic-plastic crush", xlim=(-5, 65))
    ax[1].legend(fontsize=8)
    ax[1].grid(alpha=0.3)
    sec.image(report.savefig(fig, a.out, "closed_form_contact.png"),
              "Contact force against time (linear spring) and against crush (plastic spring)")
    sec.write(a.out)


if __name__ == "__main__":
    main()
