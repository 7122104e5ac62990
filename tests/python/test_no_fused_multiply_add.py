#!/usr/bin/python3
"""The openkrash binary holds no fused multiply-add instruction.

Every kernel table must give the same bits (docs/architecture.md, "Where
SIMD lives"): the lane passes use separate IEEE multiplies and adds, built
with -ffp-contract=off. A fused a*b + c rounds once instead of twice, so one
such instruction in the AVX-512 clone would make AVX-512 machines disagree
with the rest. GCC 12 can emit them anyway: its SLP vectorizer pairs scalar
a*b - c*d / a*b + c*d into vfmaddsub/vfmsubadd inside functions compiled
for AVX-512F (which implies FMA), even with -ffp-contract=off; that is why
the nonlinear pass's one-beam path is out-of-line baseline code
(engine/nonlinear_beam.h, OneLane). The bit-for-bit tests see such a change
only when the rounding happens to differ on their models; this looks at the
code itself.
"""
import re
import subprocess
import sys

from tally import BINARY, Tally

FUSED = re.compile(r"\s(vfn?m(add|sub)(sub|add)?[0-9]{3}[ps][sd])\s")


def main():
    t = Tally()
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", BINARY], capture_output=True,
                         text=True, check=True).stdout
    fn, found, lines = "?", {}, 0
    for line in out.splitlines():
        if line.endswith(">:"):
            fn = line.split("<", 1)[1][:-2]
            continue
        lines += 1
        m = FUSED.search(line)
        if m:
            found.setdefault(fn, set()).add(m.group(1))
    # The disassembly is the program (not an empty or failed listing).
    t.check(lines > 100000, "objdump listed the program", f"{lines} instruction lines")
    t.check(not found, "no fused multiply-add instruction in " + BINARY,
            "\n      ".join(f"{f}: {sorted(v)}" for f, v in sorted(found.items())))
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
