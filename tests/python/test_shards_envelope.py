#!/usr/bin/python3
"""Two shards of a sweep started together (as a Slurm array's tasks start),
then `openkrash envelope DIR`, give what one process gives: the same case
files byte for byte, every dataset and attribute of results.h5, the same
envelope CSV (docs/cluster.md, "Slurm job arrays")."""
import pathlib
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import sweep_compare as sc  # noqa: E402


class ShardsThenEnvelope(unittest.TestCase):
    def test_two_shards_started_together_and_the_merge_equal_one_process(self):
        with tempfile.TemporaryDirectory(prefix="openkrash_shards_") as tmp:
            tmp = pathlib.Path(tmp)
            sweep = sc.write_sweep(tmp / "sweep.json", sc.GRID, sc.GRID_EXTRA)
            one = tmp / "one"
            r = sc.run("sweep", sweep, "-o", str(one), "-j", "1", "--no-progress")
            self.assertEqual(r.returncode, 0, r.stderr)
            shards = tmp / "shards"
            procs = [subprocess.Popen([sc.BINARY, "sweep", sweep, "-o", str(shards), "-j", "1", "--no-progress",
                                       "--shard", f"{k}/2"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                      text=True) for k in range(2)]
            for k, p in enumerate(procs):
                out, _ = p.communicate(timeout=120)
                # Neither is refused by the other's set-up of the directory.
                self.assertEqual(p.returncode, 0, f"shard {k}/2: {out}")
            r = sc.run("envelope", str(shards))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(len(sc.case_names(one)), 12)
            self.assertEqual(sc.differing_case_files(one, shards), [])
            self.assertGreater(sc.numeric_datasets(one), 5)
            self.assertEqual(sc.results_differences(one, shards), [])
            self.assertEqual(sc.envelope_csv(one), sc.envelope_csv(shards))


if __name__ == "__main__":
    unittest.main()
