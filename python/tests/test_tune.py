"""tune (a small budget) on the identified sample model: what it returns is the gains file it
writes, its validation is the full Monte Carlo, and its gains track within the spec."""
import os
import unittest

import pneumo
from support import data, scratch

RUNS = 10


class Tune(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = scratch()
        cls.output = os.path.join(cls.dir.name, "gains.json")
        cls.r = pneumo.tune(data("identified_model.json"), box=data("identified_box.json"),
                            trajectory=data("trajectory_gentle.json"), budget=2000, noise_draws=1, runs=RUNS,
                            threads=2, output=cls.output)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_returns_the_gains_file_it_wrote(self):
        self.assertEqual(self.r["output"], self.output)
        self.assertEqual(pneumo.read_gains(self.output), self.r["gains"])
        controller = self.r["gains"]["controller"]
        for key in ("alpha_m", "alpha_M", "lambda_per_s"):
            self.assertEqual(controller[key], self.r["controller"][key])
        self.assertTrue(self.r["gains"]["tuning"]["command"].startswith("pneumo tune "))
        self.assertIn(" --noise-joins 0 ", self.r["gains"]["tuning"]["command"])  # the default

    def test_noise_joins_is_checked_before_any_work(self):
        with self.assertRaises(ValueError):
            pneumo.tune(data("identified_model.json"), box=data("identified_box.json"), noise_joins=5000)
        with self.assertRaises(ValueError):  # beyond a double: out of range, not a crash
            pneumo.tune(data("identified_model.json"), box=data("identified_box.json"), noise_joins=10**400)
        # A bool is an int to Python: True is not one join, nor 2.0 two; counts are integers.
        for key in ("noise_joins", "noise_draws", "budget", "runs"):
            for not_a_count in (True, 2.0, "2"):
                with self.assertRaises(TypeError, msg=f"{key}={not_a_count!r}"):
                    pneumo.tune(data("identified_model.json"), box=data("identified_box.json"),
                                **{key: not_a_count})

    def test_stays_within_its_budget(self):
        tuning = self.r["tuning"]
        self.assertLessEqual(tuning["simulations"], 2000 + tuning["scenarios"])

    def test_the_validation_is_the_full_monte_carlo_and_decides_ok(self):
        v = self.r["gains"]["validation"]
        self.assertEqual(self.r["validation_runs"], 1 + 2 ** 7 + RUNS)
        self.assertEqual(v["runs"], self.r["validation_runs"])
        self.assertEqual(v["verdict"]["pass"], self.r["validation_passed"])
        self.assertEqual(self.r["ok"], self.r["validation_passed"])

    def test_the_proof_is_what_check_gains_recomputes(self):
        c = pneumo.check_gains(self.r["gains"])
        self.assertEqual(c["holds"], self.r["proof_holds"])
        # Not stale: both blocks bind the gains check_gains hashed.
        self.assertEqual(self.r["gains"]["certificate"]["binds"], c["binds"])
        self.assertEqual(self.r["gains"]["validation"]["binds"], c["binds"])

    def test_the_tuned_gains_track_the_trajectory_within_the_spec(self):
        run = pneumo.simulate(self.r["gains"], trajectory=data("trajectory_gentle.json"))
        self.assertLess(run["max_error_m"], 0.003)
        self.assertFalse(run["touched_end_stop"])

    def test_dicts_run_as_files_without_writing_anything(self):
        r = pneumo.tune(pneumo.read_model(data("identified_model.json")),
                        box=pneumo.read_box(data("identified_box.json")),
                        trajectory=pneumo.read_trajectory(data("trajectory_gentle.json")),
                        budget=2000, noise_draws=1, runs=RUNS, threads=2)
        self.assertNotIn("output", r)
        self.assertEqual(r["controller"], self.r["controller"])


if __name__ == "__main__":
    unittest.main()
