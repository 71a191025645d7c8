"""synthesize, check_gains and validate with the CLI's options; results checked against eq. 18
and the Clopper-Pearson bound computed here, and against what the CLI prints and writes."""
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


def cli_json(test, expected_code, *args):
    """The CLI's --json document for ARGS, after checking its exit code."""
    code, out = run_cli(*args, "--json")
    test.assertEqual(code, expected_code, args)
    return json.loads(out)


class CheckGains(unittest.TestCase):
    def test_the_paper_gains_fail_eq_18_on_table_i_and_python_returns_the_clis_json(self):
        r = pneumo.check_gains(data("gains_paper.json"), box=data("box_table1.json"))
        cli = cli_json(self, 1, "check-gains", data("gains_paper.json"), "--box", data("box_table1.json"))
        self.assertEqual(r, cli)  # no wall time in this document
        first, twisting = eq18(r, pneumo.read_gains(data("gains_paper.json"))["controller"])
        self.assertAlmostEqual(r["conditions"]["alpha_m_Km_minus_C"], first, delta=1e-9 * abs(first))
        self.assertAlmostEqual(r["conditions"]["twisting_margin"], twisting, delta=1e-9 * abs(twisting))
        self.assertLess(first, 0)  # alpha_m = 200 is below C / K_m
        self.assertFalse(r["holds"])
        # Table I's mass +-50 % alone bounds B/B0 by [1 - 0.05, 1 + 0.05] / [1.5, 0.5] (physics.md).
        self.assertAlmostEqual(r["K_m"]["lower"], 0.95 / 1.5, delta=1e-6)
        self.assertAlmostEqual(r["K_M"]["upper"], 1.05 / 0.5, delta=1e-6)

    def test_a_dict_gives_what_its_file_gives(self):
        gains = pneumo.read_gains(data("gains_paper.json"))
        self.assertEqual(pneumo.check_gains(gains, domain="paper"),
                         pneumo.check_gains(data("gains_paper.json"), domain="paper"))


class SynthesizeAndValidate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = scratch()
        cls.output = os.path.join(cls.dir.name, "gains.json")
        # The CLI first, then Python with the same options into the same file.
        cls.args = [data("nominal_model.json"), "--box", data("box_table1.json"), "--domain", "tube",
                    "--trajectory", data("trajectory_gentle.json"), "-o", cls.output]
        code, out = run_cli("synthesize", *cls.args, "--json")
        cls.cli_code, cls.cli = code, json.loads(out)
        cls.cli_gains = pneumo.read_gains(cls.output)
        cls.r = pneumo.synthesize(data("nominal_model.json"), box=data("box_table1.json"), domain="tube",
                                  trajectory=data("trajectory_gentle.json"), output=cls.output)
        cls.gains = pneumo.read_gains(cls.output)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_returns_the_clis_json_and_writes_its_file(self):
        self.assertEqual(self.cli_code, 0)
        self.assertEqual(self.r, self.cli)  # no wall time in this document
        self.assertEqual(self.gains, self.cli_gains)

    def test_gains_exist_for_part_of_table_i_and_meet_eq_18(self):
        r = self.r
        self.assertTrue(r["found"])
        self.assertEqual(r["output"], self.output)
        self.assertFalse(r["full_box_feasible"])
        self.assertGreater(r["box_fraction"], 0.0)
        self.assertLess(r["box_fraction"], 1.0)
        first, twisting = eq18(r["certificate"], r["controller"])
        self.assertGreater(first, 0)
        self.assertGreater(twisting, 0)
        self.assertLessEqual(r["certificate"]["conditions"]["u_peak_V"], 10.0)
        self.assertEqual(self.gains["controller"]["alpha_m"], r["controller"]["alpha_m"])

    def test_check_gains_confirms_the_synthesized_certificate(self):
        c = pneumo.check_gains(self.gains)
        self.assertTrue(c["holds"])
        self.assertEqual(c["binds"], self.gains["certificate"]["binds"])  # not stale
        self.assertLessEqual(c["C"]["upper"], self.r["certificate"]["C"]["upper"] * (1 + 0.05))

    def test_validate_returns_the_clis_json(self):
        with scratch() as d:
            path = os.path.join(d, "gains.json")
            pneumo.write_gains(path, self.gains)
            r = pneumo.validate(path, runs=20, threads=2, no_write=True)
            self.assertNotIn("validation", pneumo.read_gains(path))  # no_write
            cli = cli_json(self, 0 if r["passed"] else 1, "validate", path, "--runs", "20", "--threads", "2",
                           "--no-write")
            self.assertEqual(r, cli)  # no wall time in this document
            self.assertEqual(r["gains"], path)
            self.assertFalse(r["wrote_validation_block"])
            # Written back into a file unless no_write, as the CLI.
            written = pneumo.validate(path, runs=20, threads=1)
            self.assertTrue(written["wrote_validation_block"])
            self.assertEqual(pneumo.read_gains(path)["validation"], written["validation"])
            self.assertEqual(written["validation"]["verdict"], r["validation"]["verdict"])  # any thread count
        # 1 nominal + 2^7 corners + 20 random runs; the one-sided Clopper-Pearson bound at 95 %
        # with no failure is 1 - 0.05^(1/n), above the spec's 1 %: the verdict cannot pass.
        n = r["runs"]
        self.assertEqual(n, 1 + 128 + 20)
        v = r["validation"]["verdict"]
        if v["failures"] == 0:
            self.assertAlmostEqual(v["failure_probability_upper"], 1 - 0.05 ** (1 / n), delta=1e-9)
        self.assertFalse(v["pass"])
        self.assertFalse(r["passed"])

    def test_validate_leaves_a_dict_as_it_is(self):
        r = pneumo.validate(self.gains, runs=0, threads=2)
        self.assertFalse(r["wrote_validation_block"])
        self.assertEqual(r["runs"], 1 + 128)

    def test_validate_refuses_a_bad_sampling(self):
        with self.assertRaises(ValueError):
            pneumo.validate(self.gains, sampling="sobol")


class SynthesizeOnThePapersDomain(unittest.TestCase):
    def test_no_gains_exist_within_u_max_and_it_says_so_as_the_cli(self):
        with scratch() as d:
            output = os.path.join(d, "gains.json")
            r = pneumo.synthesize(data("nominal_model.json"), box=data("box_table1.json"), output=output)
            cli = cli_json(self, 1, "synthesize", data("nominal_model.json"), "--box", data("box_table1.json"),
                           "-o", output)
            self.assertFalse(os.path.exists(output))
        self.assertEqual(r, cli)
        self.assertFalse(r["found"])
        self.assertNotIn("output", r)
        self.assertIn("No gains", r["message"])


if __name__ == "__main__":
    unittest.main()
