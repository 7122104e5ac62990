#!/usr/bin/python3
"""`openkrash slurm` (docs/cluster.md): the scripts it writes are valid bash,
say what Slurm needs (the array range, the shard of each task, the merge's
dependency on the array), and run as Slurm would run them (each array task
with its SLURM_ARRAY_TASK_ID, then the merge) to what one process gives;
the merge fails while cases are missing. Bad options are exit 2 with one
line naming the option. scripts/slurm-local.sh submits them to a real
(one-node) Slurm."""
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import sweep_compare as sc  # noqa: E402


class SlurmScripts(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="openkrash_slurm_")
        self.tmp = pathlib.Path(self._tmp.name)
        self.sweep = sc.write_sweep(self.tmp / "sweep.json", sc.GRID, sc.GRID_EXTRA)

    def tearDown(self):
        self._tmp.cleanup()

    def test_the_array_tasks_then_the_merge_give_what_one_process_gives(self):
        out = self.tmp / "out"
        r = sc.run("slurm", self.sweep, "-o", str(out), "--array", "3", "--partition", "batch", "--time",
                   "1:00:00", "--cpus", "2", "--nodes", "4")
        self.assertEqual(r.returncode, 0, r.stderr)
        d = out / "slurm"
        self.assertIn(f"bash {d}/submit.sh", r.stdout)
        self.assertIn("--dependency=afterany:", r.stdout)
        array, merge, mpi, submit = ((d / n).read_text() for n in
                                     ("array.sbatch", "merge.sbatch", "mpi.sbatch", "submit.sh"))
        for text in (array, merge, mpi, submit):
            self.assertEqual(subprocess.run(["bash", "-n"], input=text, text=True).returncode, 0, text)
        self.assertIn("#SBATCH --array=0-2\n", array)
        self.assertIn("#SBATCH --cpus-per-task=2\n", array)
        self.assertIn("#SBATCH --partition=batch\n", array)
        self.assertIn("#SBATCH --time=1:00:00\n", array)
        self.assertIn('--shard "${SLURM_ARRAY_TASK_ID}/3"', array)
        self.assertIn(" envelope ", merge)
        self.assertIn('--dependency=afterany:"$jid"', submit)
        self.assertIn("#SBATCH --nodes=4\n", mpi)
        self.assertIn("srun --mpi=pmix", mpi)
        self.assertTrue(os.access(d / "submit.sh", os.X_OK))

        one = self.tmp / "one"
        r = sc.run("sweep", self.sweep, "-o", str(one), "-j", "1", "--no-progress")
        self.assertEqual(r.returncode, 0, r.stderr)
        env = dict(os.environ, SLURM_CPUS_PER_TASK="1")
        # Two of three tasks: the merge says cases are missing and fails.
        for k in (0, 2):
            t = subprocess.run(["bash", str(d / "array.sbatch")], capture_output=True, text=True,
                               env=dict(env, SLURM_ARRAY_TASK_ID=str(k)), cwd="/")
            self.assertEqual(t.returncode, 0, t.stdout + t.stderr)
        m = subprocess.run(["bash", str(d / "merge.sbatch")], capture_output=True, text=True, env=env, cwd="/")
        self.assertEqual(m.returncode, 1, m.stdout + m.stderr)
        self.assertIn("4 not yet run", m.stdout)
        self.assertIn("submit the array again", m.stderr)
        t = subprocess.run(["bash", str(d / "array.sbatch")], capture_output=True, text=True,
                           env=dict(env, SLURM_ARRAY_TASK_ID="1"), cwd="/")
        self.assertEqual(t.returncode, 0, t.stdout + t.stderr)
        m = subprocess.run(["bash", str(d / "merge.sbatch")], capture_output=True, text=True, env=env, cwd="/")
        self.assertEqual(m.returncode, 0, m.stdout + m.stderr)
        self.assertEqual(sc.differing_case_files(one, out), [])
        self.assertEqual(sc.results_differences(one, out), [])
        self.assertEqual(sc.envelope_csv(one), sc.envelope_csv(out))

    def test_bad_options_and_a_bad_sweep_are_exit_2_before_any_script(self):
        out = self.tmp / "out"
        for args, where in ((["--array", "0"], "--array: "), (["--array", "13"], "--array: 13 shards for 12 cases"),
                            (["--array", "2", "--time", "soon"], "--time: "),
                            (["--array", "2", "--partition", "a b"], "--partition: ")):
            r = sc.run("slurm", self.sweep, "-o", str(out), *args)
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            self.assertTrue(r.stderr.startswith(where), r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        bad = sc.write_sweep(self.tmp / "bad.json", {"/springs/pad/stifness": {"values": [1e5]}})
        r = sc.run("slurm", bad, "-o", str(out), "--array", "1")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("stifness", r.stderr)
        self.assertFalse(out.exists())


if __name__ == "__main__":
    unittest.main()
