#!/usr/bin/python3
"""`openkrash query` as its help prints it (issue 15, item 11).

Runs the example sweep the help names (cases/sweeps/example.json) into
results/sweep of a temporary directory, then runs every example line of
`openkrash query --help` as printed (shell quoting and all; ID becomes a
case id): each must exit 0 and print something, and the --where example
must select exactly the cases its expression describes. Then the columns
of `query cases`: by default the parameters, status and criteria, not the
metrics; `--columns all` every column; `--units-row` a units line under
the CSV header. Plain script: prints "N passed, M failed" and exits 1 on any
failure.
"""
import csv
import io
import json
import pathlib
import shlex
import subprocess
import sys
import tempfile


sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from tally import BINARY, ROOT, Tally  # noqa: E402

TALLY = Tally()
check = TALLY.check


def run(args, cwd):
    return subprocess.run([BINARY, *args], capture_output=True, text=True, cwd=cwd)


def help_examples(command):
    """The example lines of `openkrash COMMAND --help`, split as a shell would."""
    text = run([command, "--help"], ROOT).stdout
    lines = text[text.index("Examples:"):text.index("Exit status:")].splitlines()[1:]
    return [shlex.split(line.split("  #")[0]) for line in lines if line.startswith("  openkrash ")]


def main():
    with tempfile.TemporaryDirectory(prefix="openkrash_query_help_") as tmp:
        tmp = pathlib.Path(tmp)
        r = run(["sweep", str(ROOT / "cases" / "sweeps" / "example.json"), "-o", "results/sweep", "-j", "2",
                 "--no-progress"], tmp)
        check(r.returncode == 0, f"example sweep: {r.returncode} {r.stderr}")
        every = json.loads(run(["query", "results/sweep", "cases", "--columns", "all", "--format", "json"],
                               tmp).stdout)
        check(len(every) == 12, "the example sweep has 12 cases")
        case_id = every[0]["id"]

        examples = help_examples("query")
        check(len(examples) >= 5, f"query --help has examples: {examples}")
        wheres = 0
        for argv in examples:
            check(argv[0] == "openkrash", f"an example runs openkrash: {argv}")
            argv = [case_id if a == "ID" else a for a in argv[1:]]
            r = run(argv, tmp)
            check(r.returncode == 0 and r.stdout, f"example {argv}: exit {r.returncode}, {r.stderr!r}")
            if "--where" in argv:
                wheres += 1
                where = argv[argv.index("--where") + 1]
                check(where == 'status == "finished" and floor_g_max < 30', f"the --where example: {where!r}")
                # The same selection from the full JSON rows.
                want = sorted(c["id"] for c in every if c["status"] == "finished" and c["floor_g_max"] < 30)
                got = json.loads(run(argv + ["--format", "json"], tmp).stdout)
                check(sorted(c["id"] for c in got) == want and 0 < len(want) < 12,
                      f"--where selects the cases it says: {len(got)} of {len(want)}")
        check(wheres == 1, "query --help has one --where example")
        # The option's own description carries the same expression.
        check('\'status == "finished" and floor_g_max < 30\'' in run(["query", "--help"], ROOT).stdout,
              "the --where option's example is the one that runs")

        # Default columns: parameters, status, criteria; no metrics.
        rows = json.loads(run(["query", "results/sweep", "cases", "--format", "json"], tmp).stdout)
        check(list(rows[0]) == ["id", "label", "status", "vertical_velocity", "/springs/pad/stiffness", "pass",
                                "margin", "governing", "pass:floor_g_max", "margin:floor_g_max"],
              f"default columns: {list(rows[0])}")
        check(len(every[0]) > 40 and "masses/block/peak_accel_g" in every[0] and "message" in every[0],
              f"--columns all has every metric: {len(every[0])} columns")
        extra = json.loads(run(["query", "results/sweep", "cases", "--columns", "default,floor_g_max", "--format",
                                "json"], tmp).stdout)
        check(list(extra[0])[-1] == "floor_g_max" and len(extra[0]) == len(rows[0]) + 1,
              "--columns default,NAME adds to the defaults")
        # --where reads columns that are not shown.
        r = run(["query", "results/sweep", "cases", "--where", "floor_g_max > 30", "--format", "csv"], tmp)
        check(r.returncode == 0 and r.stdout.splitlines()[0].split(",")[0] == "id", "--where on a hidden column")

        # CSV header: the names as --where spells them; --units-row adds the units.
        cols = "id,vertical_velocity,floor_g_max,masses/block/peak_accel_t"
        plain = run(["query", "results/sweep", "cases", "--columns", cols, "--format", "csv"], tmp).stdout
        units = run(["query", "results/sweep", "cases", "--columns", cols, "--format", "csv", "--units-row"],
                    tmp).stdout
        check(plain.splitlines()[0] == cols, f"CSV header: {plain.splitlines()[0]}")
        check(units.splitlines()[0] == cols and units.splitlines()[1] == ",,g,s",
              f"--units-row: {units.splitlines()[:2]}")
        check(units.splitlines()[2:] == plain.splitlines()[1:], "--units-row changes nothing else")
        table = list(csv.reader(io.StringIO(units)))
        check(len(table) == 2 + 12, "CSV rows")
        r = run(["query", "results/sweep", "cases", "--format", "json", "--units-row"], tmp)
        check(r.returncode == 2 and r.stderr.startswith("--units-row:"), f"--units-row with json: {r.stderr!r}")
        r = run(["query", "results/sweep", "cases", "--columns", "all,id"], tmp)
        check(r.returncode == 2 and r.stderr.startswith("--columns: 'all' stands alone"),
              f"--columns all,id: {r.stderr!r}")


if __name__ == "__main__":
    try:
        main()
    except Exception as e:  # a crash is a failure, reported like one
        check(False, "exception: " + repr(e))
    sys.exit(TALLY.finish())
