#!/usr/bin/python3
"""Plots a sweep's survivability envelope as the seed's Figure 25.

    scripts/plot_envelope.py DIR [-o envelope.png]
    scripts/plot_envelope.py DIR/results.h5 [-o envelope.png]

Reads /envelopes/<name> of results.h5 (written by `openkrash envelope DIR`
or at the end of a sweep): the envelope value of the search parameter
(y) against the first `over` parameter (x), one line per value of the second
(and further) over parameters. The vertical bar at each point is the bracket
[lower = last pass, upper = first fail]. Points whose flag is not "ok" are
marked, not hidden: above_range (the limit lies above the range: triangle up
at the highest value tested), below_range (fails at the lowest value:
triangle down at it), non_monotone (cross; pass and fail alternate along the
search axis), incomplete (open square: the value rests on cases without a
result, or the bracket is wider than the tolerance; not a limit to use),
unknown (a criterion's metric is missing; listed in the title).

matplotlib (Agg) and h5py of /usr/bin/python3; writes a PNG.
"""
import argparse
import json
import pathlib
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def text(x):
    return x.decode("utf-8") if isinstance(x, bytes) else str(x)


def read(path):
    with h5py.File(path, "r") as f:
        names = list(f["envelopes"].keys()) if "envelopes" in f else []
        if not names:
            sys.exit(f"{path}: no envelope (the sweep has no \"envelope\" block)")
        ds = f["envelopes"][names[0]]
        table = ds[:]
        over = json.loads(ds.attrs["over"])
        search = text(ds.attrs["search"])
        method = text(ds.attrs.get("method", "grid"))
        criteria = json.loads(f["cases"].attrs.get("criteria", "[]")) if "cases" in f else []
    return table, over, search, method, criteria


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results", help="sweep directory or its results.h5")
    ap.add_argument("-o", "--output", default="envelope.png")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    path = pathlib.Path(a.results)
    if path.is_dir():
        path = path / "results.h5"
    table, over, search, method, criteria = read(path)

    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=120)
    xname = over[0] if over else None
    rest = over[1:]
    groups = {}
    for row in table:
        key = tuple(float(row[n]) for n in rest)
        groups.setdefault(key, []).append(row)
    flagged = []
    for key, rows in sorted(groups.items()):
        rows.sort(key=lambda r: float(r[xname]) if xname else 0.0)
        x = np.array([float(r[xname]) if xname else 0.0 for r in rows])
        v = np.array([float(r[search]) for r in rows])
        lo = np.array([float(r["lower"]) for r in rows])
        up = np.array([float(r["upper"]) for r in rows])
        flags = [text(r["flag"]) for r in rows]
        label = ", ".join(f"{n} = {k:g}" for n, k in zip(rest, key)) or "envelope"
        (line,) = ax.plot(x, v, "-o", ms=4, label=label)
        c = line.get_color()
        ok = np.isfinite(lo) & np.isfinite(up)
        if ok.any():
            ax.errorbar(x[ok], v[ok], yerr=[v[ok] - lo[ok], up[ok] - v[ok]], fmt="none", ecolor=c, alpha=0.5,
                        capsize=3)
        for xi, vi, li, ui, fl in zip(x, v, lo, up, flags):
            if fl == "above_range":
                ax.plot([xi], [li], "^", color=c, ms=9, mfc="none")
            elif fl == "below_range":
                ax.plot([xi], [ui], "v", color=c, ms=9, mfc="none")
            elif fl == "non_monotone":
                ax.plot([xi], [vi], "x", color="red", ms=10, mew=2)
            elif fl == "incomplete" and np.isfinite(vi):
                ax.plot([xi], [vi], "s", color=c, ms=10, mfc="none")
            if fl != "ok":
                flagged.append(fl)
    if xname:
        xs = np.array([float(r[xname]) for r in table])
        if (xs > 0).all() and xs.max() / xs.min() >= 10:
            ax.set_xscale("log")
        ax.set_xlabel(xname)
    ax.set_ylabel(f"{search} (largest survivable)")
    crit = ", ".join(f"{c['metric']} {'<=' if c['bound'] == 'max' else '>='} {c['limit']:g}" for c in criteria)
    title = a.title or f"Survivability envelope ({method})" + (f"\n{crit}" if crit else "")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    marks = {"above_range": ("^", "limit above the range (lower bound)"),
             "below_range": ("v", "fails at the lowest value"),
             "non_monotone": ("x", "pass/fail alternate (non-monotone)"),
             "incomplete": ("s", "incomplete: cases without a result, or bracket wider than the tolerance")}
    for fl in sorted(set(flagged)):
        if fl in marks:
            (h,) = ax.plot([], [], marks[fl][0], color="gray", mfc="none", ms=8)
            handles.append(h)
            labels.append(marks[fl][1])
    if "unknown" in flagged:
        ax.text(0.02, 0.02, "some combinations unknown: a criterion's metric is missing", transform=ax.transAxes,
                color="red", fontsize=8)
    ax.legend(handles, labels, fontsize=8)
    fig.tight_layout()
    fig.savefig(a.output)
    print(f"{a.output}: {len(table)} envelope points, flags: " +
          (", ".join(f"{f}" for f in sorted(set(text(r['flag']) for r in table)))))


if __name__ == "__main__":
    main()
