"""What the plain-script tests share: where the sources and the openkrash
binary are (OPENKRASH_SOURCE_DIR, OPENKRASH_BINARY, set by ctest), and a
tally of checks that prints "N passed, M failed" and gives the exit status."""
import os
import pathlib

ROOT = pathlib.Path(os.environ.get("OPENKRASH_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = str(pathlib.Path(os.environ.get("OPENKRASH_BINARY", str(ROOT / "build" / "openkrash"))).resolve())


class Tally:
    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, ok, what, detail=""):
        if ok:
            self.passed += 1
        else:
            self.failed += 1
            print(f"FAIL: {what}" + (f"\n      {detail}" if detail else ""))

    def finish(self):
        """Prints the counts; returns the exit status (1 on any failure)."""
        print(f"{self.passed} passed, {self.failed} failed")
        return 1 if self.failed else 0
