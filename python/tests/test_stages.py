"""synthesize, check_gains and validate with the CLI's options; results checked against eq. 18
and the Clopper-Pearson bound computed here, and against what the CLI writes."""
import json
import os
import shutil
import unittest

import pneumo
from support import data, run_cli, scratch


def eq18(certificate, controller):
    """The two conditions of eq. 18 from the certified bounds (formats.md, the certificate)."""
    C, K_m, K_M = certificate["C"]["upper"], certificate["K_m"]["lower"], certificate["K_M"]["upper"]
    a_m, a_M = controller["alpha_m"], controller["alpha_M"]
    return K_m * a_m - C, (K_m * a_M - C) - (K_M * a_m + C)


class CheckGains(unittest.TestCase):
    def test_the_paper_gains_fail_eq_18_on_table_i_as_the_cli_says(self):
        r = pneumo.check_gains(data("gains_paper.json"), box=data("box_table1.json"))
        code, out = run_cli("check-gains", data("gains_paper.json"), "--box", data("box_table1.json"), "--json")
        self.assertEqual(code, 1)
        self.assertFalse(r["ok"])
        cli = json.loads(out)
        self.assertEqual({k: r[k] for k in cli}, cli)
        first, twisting = eq18(r, pneumo.read_gains(data("gains_paper.json"))["controller"])
        self.assertAlmostEqual(r["conditions"]["alpha_m_Km_minus_C"], first, delta=1e-9 * abs(first))
        self.assertAlmostEqual(r["conditions"]["twisting_margin"], twisting, delta=1e-9 * abs(twisting))
        self.assertLess(first, 0)  # alpha_m = 200 is below C / K_m
        self.assertFalse(r["holds"])
        # Table I's mass +-50 % alone bounds B/B0 by [1 - 0.05, 1 + 0.05] / [1.5, 0.5] (physics.md).
        self.assertAlmostEqual(r["K_m"]["lower"], 0.95 / 1.5, delta=1e-6)
        self.assertAlmostEqual(r["K_M"]["upper"], 1.05 / 0.5, delta=1e-6)


class SynthesizeAndValidate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.r = pneumo.synthesize(data("nominal_model.json"), box=data("box_table1.json"), domain="tube",
                                  trajectory=data("trajectory_gentle.json"))

    def test_gains_exist_for_part_of_table_i_and_meet_eq_18(self):
        r = self.r
        self.assertTrue(r["found"])
        self.assertFalse(r["full_box_feasible"])
        self.assertGreater(r["box_fraction"], 0.0)
        self.assertLess(r["box_fraction"], 1.0)
        first, twisting = eq18(r["certificate"], r["controller"])
        self.assertGreater(first, 0)
        self.assertGreater(twisting, 0)
        self.assertLessEqual(r["certificate"]["conditions"]["u_peak_V"], 10.0)
        self.assertEqual(r["gains"]["controller"]["alpha_m"], r["controller"]["alpha_m"])

    def test_check_gains_confirms_the_synthesized_certificate(self):
        c = pneumo.check_gains(self.r["gains"])
        self.assertTrue(c["holds"])
        self.assertTrue(c["ok"])
        self.assertEqual(c["stale"], [])
        self.assertLessEqual(c["C"]["upper"], self.r["certificate"]["C"]["upper"] * (1 + 0.05))

    def test_validate_gives_the_verdict_the_cli_writes(self):
        with scratch() as d:
            path = os.path.join(d, "gains.json")
            pneumo.write_gains(path, self.r["gains"])
            cli_copy = os.path.join(d, "cli_gains.json")
            shutil.copy(path, cli_copy)
            block = pneumo.validate(path, runs=20, threads=2, no_write=True)
            self.assertNotIn("validation", pneumo.read_gains(path))  # no_write
            code, _ = run_cli("validate", cli_copy, "--runs", "20", "--threads", "2")
            cli = pneumo.read_gains(cli_copy)["validation"]
            self.assertEqual(code, 0 if block["verdict"]["pass"] else 1)
            for key in ("verdict", "aggregates", "worst_runs", "runs", "seed", "sampling", "box", "plant"):
                self.assertEqual(block[key], cli[key], key)
            # Written back into a file unless no_write, as the CLI.
            written = pneumo.validate(path, runs=20, threads=1)
            self.assertEqual(pneumo.read_gains(path)["validation"]["verdict"], written["verdict"])
            self.assertEqual(written["verdict"], block["verdict"])  # any thread count
        # 1 nominal + 2^7 corners + 20 random runs; the one-sided Clopper-Pearson bound at 95 %
        # with no failure is 1 - 0.05^(1/n), above the spec's 1 %: the verdict cannot pass.
        n = block["runs"]
        self.assertEqual(n, 1 + 128 + 20)
        v = block["verdict"]
        if v["failures"] == 0:
            self.assertAlmostEqual(v["failure_probability_upper"], 1 - 0.05 ** (1 / n), delta=1e-9)
        self.assertFalse(v["pass"])

    def test_validate_refuses_a_bad_sampling(self):
        with self.assertRaises(ValueError):
            pneumo.validate(self.r["gains"], sampling="sobol")


class SynthesizeOnThePapersDomain(unittest.TestCase):
    def test_no_gains_exist_within_u_max_and_it_says_so(self):
        r = pneumo.synthesize(data("nominal_model.json"), box=data("box_table1.json"))
        self.assertFalse(r["found"])
        self.assertNotIn("gains", r)
        self.assertIn("No gains", r["message"])


if __name__ == "__main__":
    unittest.main()
