#!/usr/bin/python3
"""Checks schemas/sweep.schema.json (JSON Schema 2020-12) against sweep files.

Every sweep under cases/sweeps/ must validate (none yet: inline examples stand
in), and a few bad inputs must be rejected. Plain script, no pytest: run with
/usr/bin/python3 (Debian's python3-jsonschema); exits non-zero on failure.
"""
import json
import os
import pathlib
import sys

import jsonschema

ROOT = pathlib.Path(os.environ.get("OPENKRASH_SOURCE_DIR",
                                   pathlib.Path(__file__).resolve().parents[2]))
SCHEMA_PATH = ROOT / "schemas" / "sweep.schema.json"
SWEEPS_DIR = ROOT / "cases" / "sweeps"


sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
from jsonc import strip_comments  # noqa: E402


def load_jsonc(text):
    return json.loads(strip_comments(text))


DOC_EXAMPLE = """{
  "schema": "openkrash.sweep/1",
  "model": "../cases/helicopter.json",
  "parameters": {
    "vertical_velocity": {"range": [6, 14], "steps": 9},
    "pitch_deg": {"values": [-10, 0, 10]},
    "roll_deg": {"values": [0, 10]},
    "/beams/frame_L/section/A": {"values": [4e-4, 6e-4]}
  },
  "design": "full_factorial",         // | "latin_hypercube" | "monte_carlo" | "list" | "centered"
  "samples": 200, "seed": 1,
  "criteria": {"dri_max": 19.0, "hic_max": 1000, "floor_g_max": 30, "volume_loss_max": 0.15},
  "envelope": {"over": ["pitch_deg", "roll_deg"], "search": "vertical_velocity",
               "method": "bisection", "tolerance": 0.1},
  "outputs": {"time_histories": true, "output_dt": 1e-4}
}"""

GOOD_INLINE = {
    "docs/sweep-format.md example": DOC_EXAMPLE,
    "latin hypercube with distributions": """{
      "schema": "openkrash.sweep/1", "model": "m.json",  /* block comment */
      "design": "latin_hypercube", "samples": 100, "seed": 7,
      "parameters": {
        "vertical_velocity": {"range": [6, 14]},
        "friction": {"distribution": "normal", "mean": 0.4, "sd": 0.1, "range": [0.1, 0.8]},
        "pitch_deg": {"distribution": "uniform", "range": [-10, 10]},
        "/masses/seat/mass": {"values": [80, 95]},
        "scale:/curves/subfloor": {"range": [0.6, 1.4]}
      }
    }""",
    "float64 deflated outputs": """{
      "schema": "openkrash.sweep/1", "model": "m.json",
      "parameters": {"pitch_deg": {"values": [0, 5]}},
      "outputs": {"time_histories": true, "precision": "float64", "compression": "deflate"}
    }""",
    "restart from a saved state": """{
      "schema": "openkrash.sweep/1", "model": "m.json", "restart": "approach.h5@0.5",
      "parameters": {"/ground/friction": {"values": [0.2, 0.5]}}
    }""",
    "centered with base and metric limits": """{
      "schema": "openkrash.sweep/1", "model": "m.json", "design": "centered",
      "parameters": {"pitch_deg": {"values": [-10, 0, 10], "base": 0}},
      "criteria": {"metrics": [{"metric": "seat_g", "max": 25},
                               {"metric": "stroke", "min": 0.01, "max": 0.3}]},
      "name": "a // not a comment", "description": "quotes \\" and /* stay */"
    }""",
}

# Each bad input: (what, document) and the schema must reject it.
BASE = {"schema": "openkrash.sweep/1", "model": "m.json",
        "parameters": {"pitch_deg": {"values": [0, 5]}}}


def with_(**changes):
    doc = json.loads(json.dumps(BASE))
    doc.update(changes)
    return doc


BAD = {
    "unknown design": with_(design="sobol"),
    "unknown top-level key": with_(colour="red"),
    "unknown schema": with_(schema="openkrash.sweep/2"),
    "missing model": {k: v for k, v in BASE.items() if k != "model"},
    "unknown parameter name": with_(parameters={"pitch": {"values": [0]}}),
    "bad pointer escape": with_(parameters={"/beams/a~2": {"values": [0]}}),
    "scale without a pointer": with_(parameters={"scale:curves/x": {"values": [1]}}),
    "empty values": with_(parameters={"pitch_deg": {"values": []}}),
    "steps below 1": with_(parameters={"pitch_deg": {"range": [0, 1], "steps": 0}}),
    "values and range together": with_(parameters={"pitch_deg": {"values": [0], "range": [0, 1]}}),
    "range of three": with_(parameters={"pitch_deg": {"range": [0, 1, 2], "steps": 2}}),
    "normal without sd": with_(parameters={"pitch_deg": {"distribution": "normal", "mean": 0}}),
    "random design without samples": with_(design="monte_carlo",
                                           parameters={"pitch_deg": {"range": [0, 1]}}),
    "samples zero": with_(design="monte_carlo", samples=0,
                          parameters={"pitch_deg": {"range": [0, 1]}}),
    "negative tolerance": with_(envelope={"over": [], "search": "pitch_deg",
                                          "method": "bisection", "tolerance": -0.1}),
    "bisection without tolerance": with_(envelope={"over": [], "search": "pitch_deg",
                                                   "method": "bisection"}),
    "criterion without bound": with_(criteria={"metrics": [{"metric": "seat_g"}]}),
    "non-positive dri_max": with_(criteria={"dri_max": 0}),
    "unknown outputs key": with_(outputs={"h5": True}),
    "unknown output precision": with_(outputs={"precision": "float16"}),
    "unknown compression": with_(outputs={"compression": "gzip"}),
    "restart is not a string": with_(restart=3),
    "empty restart": with_(restart=""),
}
# Not expressible in JSON Schema and left to the program: range lo >= hi,
# list-design lengths, envelope names among the parameters, model existence.

passed = failed = 0


def check(ok, what):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print("FAIL:", what)


def main():
    schema = json.loads(SCHEMA_PATH.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    check(True, "schema is valid 2020-12")

    check(strip_comments('{"a": "x // y", // c\n "b": 1}') == '{"a": "x // y", \n "b": 1}',
          "comment stripper keeps // inside strings")

    files = sorted(SWEEPS_DIR.glob("*.json")) if SWEEPS_DIR.is_dir() else []
    for path in files:
        errors = list(validator.iter_errors(load_jsonc(path.read_text())))
        for e in errors:
            print(f"{path}:/{'/'.join(map(str, e.absolute_path))}: {e.message}")
        check(not errors, f"{path} validates")
    if not files:
        print("no sweep files under cases/sweeps/: validating inline examples")
    for name, text in GOOD_INLINE.items():
        errors = list(validator.iter_errors(load_jsonc(text)))
        for e in errors:
            print(f"{name}:/{'/'.join(map(str, e.absolute_path))}: {e.message}")
        check(not errors, f"inline example '{name}' validates")

    for name, doc in BAD.items():
        check(not validator.is_valid(doc), f"bad input '{name}' is rejected")

    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
