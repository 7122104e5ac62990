"""Shared pieces of the aircraft checks (scripts/validation/check_*.py):
running a model (as given or changed), the energy and NaN checks every model
must pass, and the Markdown table of a comparison.

A check script runs its models into a temporary folder, compares, writes
docs/validation/<name>.md (one "## " section) and its PNGs, and exits non-zero
only when it could not run; a comparison outside its tolerance is marked in
the table, not hidden.
"""
import copy
import json
import math
import pathlib
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import jsonc  # noqa: E402
import runfile  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
MPS_PER_FTS = 0.3048


def load_model(path):
    return json.loads(jsonc.strip_comments(pathlib.Path(path).read_text()))


def by_id(items, eid):
    for x in items:
        if x["id"] == eid:
            return x
    raise KeyError(eid)


def run_model(binary, model, work, name):
    """Runs a model (a path, or a dict written to work/name.json) with
    `openkrash run`; returns (RunFile, stdout). Raises on a failed run."""
    r = runfile.run_model(binary, model, pathlib.Path(work) / f"{name}.h5")
    return r, r.stdout


def variant(model, edits):
    """A deep copy of the model with edits applied: {(kind, id, key...): f}
    where f maps the old value to the new one."""
    m = copy.deepcopy(model)
    for path, f in edits.items():
        obj = m
        kind, *rest = path
        if kind == "curves" and len(rest) == 1:
            m["curves"][rest[0]] = f(m["curves"][rest[0]])
            continue
        if kind == "curves":
            obj = m["curves"][rest[0]]
            rest = rest[1:]
        elif kind in ("masses", "beams", "springs"):
            obj = by_id(m[kind], rest[0])
            rest = rest[1:]
        else:
            obj = m[kind]
        for k in rest[:-1]:
            obj = obj[k]
        obj[rest[-1]] = f(obj[rest[-1]])
    return m


def scale_curve_loads(curve, s):
    """The curve with every load (not deflection) times s."""
    c = copy.deepcopy(curve)
    if c["type"] == "load_deflection":
        c["points"] = [[d, f * s] for d, f in c["points"]]
    elif c["type"] == "crush_plateau":
        c["F_plateau"] *= s
        c["k"] *= s
        c["k_dense"] *= s
    elif c["type"] == "elastic_plastic":
        c["Fy"] *= s
        c["k"] *= s
    else:
        raise ValueError(c["type"])
    return c


def nan_free(run):
    """The datasets of the run file that hold a NaN or an infinity, except
    where NaN marks a missing value by design: arrays that declare a NaN
    _FillValue (layout /2, docs/results-format.md) and layout /1's
    ruptured_at."""
    bad = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f" and "ruptured_at" not in name:
            fill = obj.attrs.get("_FillValue")
            if fill is not None and bool(np.isnan(fill)):
                return
            if not np.all(np.isfinite(obj[...])):
                bad.append(name)

    run.f.visititems(visit)
    return bad


def energy_checks(run):
    """Rows (quantity, reference, source, value, error, ok) of the energy
    balance every model must close: drift within 1 % of the initial KE, FE
    and DE never decreasing, no NaN."""
    ke0 = run.energy("KE")[0]
    total = run.energy("total")
    drift = float(np.max(np.abs(total - total[0])) / ke0)
    rows = [("max abs(E_TOT - E_TOT(0)) / KE(0)", "<= 0.01", "issue 17: energy closes within 1 %",
             f"{drift:.2e}", "", drift <= 0.01)]
    for k in ("FE", "DE"):
        e = run.energy(k)
        dec = float(np.min(np.diff(e))) if len(e) > 1 else 0.0
        # float32 storage: a step back of a few ulp of the value is storage round-off.
        tol = 4 * np.finfo(np.float32).eps * max(1.0, float(np.max(np.abs(e))))
        rows.append((f"{k} never decreases (smallest step)", ">= 0", "docs/energy-balance.md",
                     f"{dec:.3g} J", "", dec >= -tol))
    bad = nan_free(run)
    rows.append(("datasets holding NaN or inf", "0", "issue 17", str(len(bad)), ", ".join(bad[:3]), not bad))
    rows.append(("run status", "finished", "", run.status, "", run.status == "finished"))
    return rows


def energy_section(run):
    """The energy table of a run (energy_checks)."""
    return table(energy_checks(run))


def err(value, ref):
    if ref == 0:
        return f"{value - ref:+.3g}"
    return f"{(value - ref) / abs(ref) * 100:+.1f} %"


# Rows compared against a tolerance so far, and how many fell outside it
# (the section's summary line, which scripts/validate.sh tabulates).
TALLY = [0, 0]


def summary_line():
    n, m = TALLY
    return f"{n - m} of {n} compared quantities within tolerance" + (
        f"; **{m} outside** (marked below)." if m else ".")


def table(rows, header=("quantity", "reference", "source", "OpenKRASH", "error")):
    """Markdown table; a row may carry one item more than the header: ok
    (False marks the row's last cell)."""
    n = len(header)
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * n]
    for r in rows:
        cells = [str(c) for c in r[:n]]
        if len(r) > n and r[n] is not None:
            TALLY[0] += 1
            TALLY[1] += 0 if bool(r[n]) else 1
        if len(r) > n and r[n] is not None and not bool(r[n]):
            cells[-1] = (cells[-1] + " **outside tolerance**").strip()
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def args(description):
    import argparse
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--bin", default=str(ROOT / "build" / "openkrash"))
    ap.add_argument("--out", default=str(ROOT / "docs" / "validation"))
    ap.add_argument("--work", default=None, help="temporary folder (default: build/validation/<name>)")
    return ap.parse_args()


def g0_of(run):
    return run.g()


def summary(run, key, default=math.nan):
    """A /summary metric; '/' and '.' separators are the same name."""
    return float(run.summary.get(key, run.summary.get(key.replace("/", "."), default)))
