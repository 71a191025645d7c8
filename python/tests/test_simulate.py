"""One closed loop of the shipped gains: the time series as arrays, tracking within the spec."""
import json
import math
import os
import unittest

import numpy as np

import pneumo
from support import data, run_cli, scratch

GAINS = data("gains_hand_tuned.json")


def paper_samples(sample_time_s):
    with open(data("trajectory_paper.json")) as f:
        segments = json.load(f)["segments"]
    duration = sum(s.get("hold_s", 0.0) + s.get("duration_s", 0.0) for s in segments)
    return math.floor(duration / sample_time_s + 1e-9) + 1


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.loop = pneumo.simulate(GAINS)
        cls.spec = pneumo.default_spec()

    def limit(self, metric):
        return next(r["max"] for r in self.spec["rules"] if r["metric"] == metric)

    def test_arrays_cover_the_paper_trajectory_at_the_sample_time(self):
        n = paper_samples(0.004)  # the gains were not validated: the paper's trajectory
        for key in ("t_s", "y_m", "true_y_m", "y_ref_m", "v_m_s", "u_V", "p_P_Pa", "p_N_Pa", "s"):
            self.assertIsInstance(self.loop[key], np.ndarray)
            self.assertEqual(self.loop[key].shape, (n,), key)
        self.assertEqual(self.loop["samples"], n)
        np.testing.assert_allclose(np.diff(self.loop["t_s"]), 0.004, rtol=1e-9)

    def test_tracking_error_is_within_the_spec(self):
        e = self.loop["true_y_m"] - self.loop["y_ref_m"]
        self.assertLess(np.max(np.abs(e)), self.limit("max_error_m"))
        # The metric is that same maximum, computed by the simulator's accumulator.
        self.assertAlmostEqual(self.loop["max_error_m"], np.max(np.abs(e)), delta=1e-12)
        self.assertAlmostEqual(self.loop["rms_error_m"], np.sqrt(np.mean(e ** 2)), delta=1e-6)
        self.assertFalse(self.loop["touched_end_stop"])

    def test_the_input_stays_within_u_max_and_the_pressures_within_supply(self):
        self.assertLessEqual(np.max(np.abs(self.loop["u_V"])), 10.0)
        for p in ("p_P_Pa", "p_N_Pa"):
            self.assertTrue(np.all(self.loop[p] > 0.9e5) and np.all(self.loop[p] < 7.0e5), p)

    def test_the_same_as_the_cli(self):
        code, out = run_cli("simulate", GAINS, "--json")
        self.assertEqual(code, 0)
        cli = json.loads(out)
        self.assertEqual({k: self.loop[k] for k in cli}, cli)

    def test_rig_plant_with_another_mass_and_a_log(self):
        with scratch() as d:
            log_path = os.path.join(d, "run.csv")
            r = pneumo.simulate(GAINS, plant="rig", mass_kg=17.0, seed=3, log=log_path)
            log = pneumo.read_log(log_path)
        self.assertEqual(r["mass_kg"], 17.0)
        self.assertEqual(log["mass_kg"], 17.0)
        np.testing.assert_allclose(log["y_ref_m"], r["y_ref_m"], rtol=0, atol=1e-12)
        self.assertLess(r["max_error_m"], self.limit("max_error_m"))

    def test_the_seed_drives_the_sensor_noise_only(self):
        a = pneumo.simulate(GAINS, seed=5)
        b = pneumo.simulate(GAINS, seed=5)
        c = pneumo.simulate(GAINS, seed=6)
        np.testing.assert_array_equal(a["y_m"], b["y_m"])
        self.assertFalse(np.array_equal(a["y_m"], c["y_m"]))
        exact = pneumo.simulate(GAINS, ideal_sensors=True)
        np.testing.assert_array_equal(exact["y_m"], exact["true_y_m"])

    def test_a_gains_dict_runs_as_its_file(self):
        r = pneumo.simulate(pneumo.read_gains(GAINS))
        np.testing.assert_array_equal(r["u_V"], self.loop["u_V"])

    def test_bad_options_are_refused(self):
        with self.assertRaises(ValueError):
            pneumo.simulate(GAINS, plant="bench")
        with self.assertRaises(ValueError):
            pneumo.simulate(GAINS, mass_kg=-1.0)


if __name__ == "__main__":
    unittest.main()
