#!/usr/bin/python3
"""Plots the transport sweep (cases/sweeps/transport-sink-pitch-crush.json)
as the seed paper's Figures 25 and 26.

    scripts/plot_transport_sweep.py DIR [-o OUTDIR] [--bin build/openkrash]

Reads the sweep through the command line (`openkrash query DIR envelope
--format csv` and `openkrash query DIR cases --columns all --format csv`), so it does not
depend on the layout of results.h5, and writes:
  OUTDIR/transport_envelope.png  survivable sink speed against pitch, one
      line per lower-lobe crush strength, each point marked by the criterion
      that governs it (floor g or crush), the bracket [last pass, first
      fail] as a bar (Figure 25 style);
  OUTDIR/transport_crush.png     the largest lower-lobe crush along the
      fuselage of the last passing case at each crush strength, pitch 0,
      and at each pitch, the middle strength (Figure 26 style).
Units: the model's in/s and lbf are shown as ft/s and lb/in of fuselage
(F_plateau over the 130 in station).
matplotlib (Agg) of /usr/bin/python3.
"""
import argparse
import csv
import io
import pathlib
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CRUSH = "/curves/lower_lobe/F_plateau"
STATION_IN = 130.0


def query(binary, d, what):
    # Every column: the crush metrics are not among the cases' default columns.
    out = subprocess.run([binary, "query", str(d), what, "--columns", "all", "--format", "csv"], capture_output=True,
                         text=True, check=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def col(row, name):
    """A column by name; metric names match with '/' or '.' as separators."""
    if name in row:
        return row[name]
    alt = name.replace("/", ".")
    for k, v in row.items():
        if k.replace("/", ".") == alt:
            return v
    raise KeyError(name)


def stations(row):
    out = []
    for k in row:
        kk = k.replace("/", ".")
        if kk.startswith("springs.fuselage_") and kk.endswith(".max_crush"):
            out.append(int(kk.split(".")[1].split("_")[1]))
    return sorted(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="sweep output directory")
    ap.add_argument("-o", "--out", default=None, help="directory for the PNGs (default: DIR)")
    ap.add_argument("--bin", default=str(pathlib.Path(__file__).resolve().parents[1] / "build" / "openkrash"))
    a = ap.parse_args()
    out = pathlib.Path(a.out or a.dir)
    out.mkdir(parents=True, exist_ok=True)
    env = query(a.bin, a.dir, "envelope")
    cases = [c for c in query(a.bin, a.dir, "cases") if c.get("status") == "finished"]

    # Figure 25 style: envelope.
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    strengths = sorted({float(col(r, CRUSH)) for r in env})
    markers = {"floor_g_max": "o", "crush": "s"}
    for s in strengths:
        rows = sorted([r for r in env if float(col(r, CRUSH)) == s], key=lambda r: float(r["pitch_deg"]))
        x = np.array([float(r["pitch_deg"]) for r in rows])
        v = np.array([float(r["vertical_velocity"]) for r in rows]) / 12.0
        lo = np.array([float(r["lower"]) for r in rows]) / 12.0
        up = np.array([float(r["upper"]) for r in rows]) / 12.0
        (line,) = ax.plot(x, v, "-", label=f"lower-lobe crush {s / STATION_IN:.0f} lb/in")
        ax.vlines(x, lo, up, color=line.get_color(), lw=3, alpha=0.35)
        for xi, vi, r in zip(x, v, rows):
            gov = r.get("governing", "")
            key = "crush" if "max_crush" in gov else "floor_g_max"
            ax.plot(xi, vi, markers[key], color=line.get_color(), ms=6, mfc="white" if key == "crush" else None)
    ax.plot([], [], "ko", label="governed by floor g (14 g)")
    ax.plot([], [], "ks", mfc="white", label="governed by lower-lobe crush (floor reached)")
    ax.set(xlabel="pitch at impact, deg (nose up +)", ylabel="survivable sink speed, ft/s",
           title="Transport velocity envelope (CID stick model, 151.5 kt, symmetric)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "transport_envelope.png", dpi=110, metadata={"Software": None})
    plt.close(fig)

    # Figure 26 style: crush along the fuselage at the last passing case.
    def last_pass(pitch, s):
        rows = [r for r in env if float(r["pitch_deg"]) == pitch and float(col(r, CRUSH)) == s]
        if not rows:
            return None
        lower = float(rows[0]["lower"])
        cand = [c for c in cases if float(c["pitch_deg"]) == pitch and float(col(c, CRUSH)) == s
                and abs(float(c["vertical_velocity"]) - lower) < 1e-6]
        return cand[0] if cand else None

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    st = stations(cases[0]) if cases else []
    pitches = sorted({float(r["pitch_deg"]) for r in env})
    for s in strengths:
        c = last_pass(0.0, s) if 0.0 in pitches else None
        if c is None:
            continue
        y = [max(0.0, float(col(c, f"springs.fuselage_{k}.max_crush"))) for k in st]
        ax[0].plot(st, y, "o-", label=f"{s / STATION_IN:.0f} lb/in, sink {float(c['vertical_velocity']) / 12:.1f} ft/s")
    mid = strengths[len(strengths) // 2] if strengths else None
    for p in pitches:
        c = last_pass(p, mid)
        if c is None:
            continue
        y = [max(0.0, float(col(c, f"springs.fuselage_{k}.max_crush"))) for k in st]
        ax[1].plot(st, y, "o-", label=f"pitch {p:+g}°, sink {float(c['vertical_velocity']) / 12:.1f} ft/s")
    for axx, title in ((ax[0], "pitch 0, by crush strength"),
                       (ax[1], f"{(mid or 0) / STATION_IN:.0f} lb/in, by pitch")):
        axx.axhline(59.2, color="k", ls=":", lw=0.8)
        axx.set(xlabel="model fuselage station FS (in aft of the nose)", ylabel="max lower-lobe crush, in",
                title=f"crush at the envelope: {title}")
        axx.grid(alpha=0.3)
        axx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "transport_crush.png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    print(f"{out / 'transport_envelope.png'}\n{out / 'transport_crush.png'}")


if __name__ == "__main__":
    main()
