"""identify on the sample logs recovers the virtual rig's truth (data/rig_default.json and the
masses the logs were recorded with, data/regenerate.sh)."""
import json
import os
import unittest

import numpy as np

import pneumo
from support import data, run_cli, scratch

LOGS = [data("logs", "tracking_17kg.csv"), data("logs", "tracking_27kg.csv")]
HELD_OUT = data("logs", "tracking_47kg_validation.csv")
FLOWS = [data("flow_bench_P.csv"), data("flow_bench_N.csv")]
TRUE_MASS_KG = {LOGS[0]: 17.0, LOGS[1]: 27.0, HELD_OUT: 47.0}  # regenerate.sh's --mass


def assert_same_as_cli(test, py, cli):
    """PY equals the CLI's document CLI but for the wall time and the covariance's last digits."""
    py, cli = json.loads(json.dumps(py)), json.loads(json.dumps(cli))
    for j in (py, cli):
        del j["fit"]["solver"]["time_s"]  # the one wall time in the document
    # The covariance's square roots and correlations, and the box's mass, viscous and dry friction
    # widths made of them (identify/src/uncertainty.cpp), come out of ATLAS/Eigen with a summation
    # order that follows the heap's alignment: the CLI itself, run again with a longer -o path,
    # moves them by up to 1.1e-14 relative. They are compared to 1e-12; all else exactly.
    covariance = [("parameters", "std"), ("logs", "mass_std_kg"), ("validation", "mass_std_kg"),
                  ("strong_correlations", "rho")]
    box_widths = ["mass_rel", "viscous_rel", "dry_friction_rel"]
    def pop_covariance(j):
        out = {("box", key): j["box"].pop(key) for key in box_widths}
        for items, key in covariance:
            group = j["fit"][items]  # parameters by name, the others a list
            for i, item in (group.items() if isinstance(group, dict) else enumerate(group)):
                out[(items, i, key)] = item.pop(key)
        return out
    py_cov, cli_cov = pop_covariance(py), pop_covariance(cli)
    test.assertEqual(py, cli)
    test.assertEqual(py_cov.keys(), cli_cov.keys())
    for where, value in cli_cov.items():
        if value is None:  # a parameter held fixed has no standard deviation
            test.assertIsNone(py_cov[where], where)
        else:
            test.assertAlmostEqual(py_cov[where], value, delta=1e-12 * abs(value), msg=where)


class Identify(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = scratch()
        cls.output = os.path.join(cls.dir.name, "model.json")
        cls.box_out = os.path.join(cls.dir.name, "box.json")
        flows = FLOWS
        # The CLI first, then Python with the same options into the same files.
        code, out = run_cli("identify", *LOGS, "--initial", data("nominal_model.json"), "--flow", *flows,
                            "--validate-on", HELD_OUT, "-o", cls.output, "--box-out", cls.box_out, "--json")
        cls.cli_code, cls.cli = code, json.loads(out)
        cls.r = pneumo.identify(LOGS, initial=data("nominal_model.json"), flows=flows,
                                validate_on=[HELD_OUT], output=cls.output, box_out=cls.box_out)
        cls.model = pneumo.read_model(cls.output)
        with open(data("rig_default.json")) as f:
            cls.rig = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_converges(self):
        self.assertEqual(self.r["status"], "converged", self.r["message"])
        self.assertEqual(self.cli_code, 0)

    def test_returns_the_clis_json(self):
        assert_same_as_cli(self, self.r, self.cli)

    def test_the_coverage_options_are_the_clis(self):
        with scratch() as d:
            output = os.path.join(d, "model.json")
            code, out = run_cli("identify", LOGS[0], "--initial", data("nominal_model.json"), "--flow", *FLOWS,
                                "--trajectory", data("trajectory_gentle.json"), "-o", output, "--json")
            self.assertEqual(code, 0)
            r = pneumo.identify([LOGS[0]], initial=data("nominal_model.json"), flows=FLOWS,
                                trajectory=data("trajectory_gentle.json"), output=output)
            assert_same_as_cli(self, r, json.loads(out))
            self.assertIn(data("trajectory_gentle.json"), r["fit"]["coverage"]["operating"])
            quiet = pneumo.identify([LOGS[0]], initial=data("nominal_model.json"), flows=FLOWS, no_coverage=True)
            self.assertNotIn("coverage", quiet["fit"])

    def test_a_model_the_cli_refuses_to_write_raises_as_the_cli_prints_nothing(self):
        # One log, no bench: psi comes out negative near supply, where no data reach.
        with scratch() as d:
            output = os.path.join(d, "model.json")
            code, out = run_cli("identify", LOGS[0], "--initial", data("nominal_model.json"), "-o", output, "--json")
            self.assertEqual((code, out), (1, ""))
            with self.assertRaisesRegex(RuntimeError, "pneumo identify: no result"):
                pneumo.identify([LOGS[0]], initial=data("nominal_model.json"), output=output)
            self.assertFalse(os.path.exists(output))

    def test_masses_of_the_fitted_logs_within_2_percent(self):
        fits = self.r["fit"]["logs"]
        self.assertEqual([f["name"] for f in fits], LOGS)
        for f in fits:
            self.assertAlmostEqual(f["mass_kg"], TRUE_MASS_KG[f["name"]], delta=0.02 * TRUE_MASS_KG[f["name"]])

    def test_mass_of_the_held_out_log_within_3_percent(self):
        (f,) = self.r["fit"]["validation"]
        self.assertEqual(f["name"], HELD_OUT)
        self.assertAlmostEqual(f["mass_kg"], 47.0, delta=0.03 * 47.0)

    def test_polytropic_k_and_coulomb_friction_of_the_rig(self):
        m = self.model
        self.assertAlmostEqual(m["gas"]["polytropic_k"], self.rig["gas"]["polytropic_k"], delta=0.01 * 1.2)
        coulomb = self.rig["friction"]["coulomb_N"]
        self.assertAlmostEqual(m["mechanics"]["dry_friction_N"], coulomb, delta=0.05 * coulomb)

    def test_writes_the_model_and_the_box_it_returns(self):
        self.assertEqual(self.r["model"], self.output)
        self.assertEqual(self.r["box_out"], self.box_out)
        self.assertEqual(pneumo.read_box(self.box_out), self.r["box"])

    def test_pressure_fit_of_the_returned_traces_agrees_with_the_reported_percent(self):
        log = pneumo.read_log(LOGS[1])
        trace = pneumo.simulate_pressures(self.model, log)
        self.assertEqual(trace["t_s"].shape, log["t_s"].shape)
        np.testing.assert_array_equal(trace["p_P_Pa"], log["p_P_Pa"])
        # NRMSE fit, 100 (1 - |p - p_model| / |p - mean p|), computed here from the traces.
        for chamber in ("P", "N"):
            p, q = trace["p_%s_Pa" % chamber], trace["p_%s_model_Pa" % chamber]
            fit = 100 * (1 - np.linalg.norm(p - q) / np.linalg.norm(p - p.mean()))
            reported = self.r["fit"]["logs"][1]["p_%s_fit_percent" % chamber]
            self.assertGreater(fit, 85.0)
            self.assertAlmostEqual(fit, reported, delta=1.0)

    def test_logs_as_dicts_give_the_same_masses(self):
        r = pneumo.identify([pneumo.read_log(p) for p in LOGS], initial=pneumo.read_model(data("nominal_model.json")),
                            flows=[data("flow_bench_P.csv"), data("flow_bench_N.csv")])
        self.assertEqual(r["status"], "converged")
        self.assertNotIn("model", r)  # no output=: a temporary file
        for a, b in zip(r["fit"]["logs"], self.r["fit"]["logs"]):
            self.assertAlmostEqual(a["mass_kg"], b["mass_kg"], delta=1e-6 * b["mass_kg"])
        # A dict is named by the temporary file it was written to.
        self.assertEqual(os.path.basename(r["fit"]["logs"][0]["name"]), "logs[0].csv")

    def test_phi_bound_is_the_clis(self):
        with scratch() as d:
            output = os.path.join(d, "model.json")
            code, out = run_cli("identify", LOGS[0], "--initial", data("nominal_model.json"), "--flow", *FLOWS,
                                "--phi-bound", "absolute", "-o", output, "--json")
            self.assertEqual(code, 0)
            r = pneumo.identify([LOGS[0]], initial=data("nominal_model.json"), flows=FLOWS,
                                phi_bound="absolute", output=output)
            assert_same_as_cli(self, r, json.loads(out))
            self.assertEqual(r["box"]["phi_rel"], 0.0)
            self.assertGreater(r["box"]["phi_abs_kg_per_s"], 0.0)
            self.assertNotIn("phi_abs_kg_per_s", self.r["box"])  # the default: relative

    def test_bad_options_are_refused_before_the_fit(self):
        with self.assertRaises(ValueError):
            pneumo.identify(LOGS, initial=data("nominal_model.json"), dead_volumes="loose")
        with self.assertRaises(ValueError):
            pneumo.identify(LOGS, initial=data("nominal_model.json"), phi_bound="peak")
        with self.assertRaises(ValueError):
            pneumo.identify(LOGS, initial=data("nominal_model.json"), threads=-1)
        with self.assertRaises(ValueError):
            pneumo.identify(LOGS, initial=data("nominal_model.json"), valve_lag_ms="soon")
        with self.assertRaises(ValueError):
            pneumo.identify(LOGS, initial=data("nominal_model.json"), valve_lag_ms=-1.0)
        for not_a_lag in (True, [2.0], None):
            with self.assertRaises(TypeError):
                pneumo.identify(LOGS, initial=data("nominal_model.json"), valve_lag_ms=not_a_lag)

    def test_valve_lag_reaches_the_fit_and_simulate_pressures(self):
        with scratch() as tmp:
            out = os.path.join(tmp, "model.json")
            r = pneumo.identify(LOGS[:1], initial=data("nominal_model.json"), valve_lag_ms=2.0,
                                flows=[data("flow_bench_P.csv"), data("flow_bench_N.csv")],
                                output=out)
            with open(out) as f:
                model = json.load(f)
        self.assertEqual(r["status"], "converged")
        self.assertEqual(r["fit"]["valve_lag"]["lag_s"], 0.002)
        self.assertFalse(r["fit"]["valve_lag"]["estimated"])
        # simulate_pressures puts u through the model's 2 ms lag, as the fit did: its traces
        # reproduce the reported fit, and the same model without the lag gives other traces.
        trace = pneumo.simulate_pressures(model, pneumo.read_log(LOGS[0]))
        p, q = trace["p_P_Pa"], trace["p_P_model_Pa"]
        fit = 100 * (1 - np.linalg.norm(p - q) / np.linalg.norm(p - p.mean()))
        self.assertAlmostEqual(fit, r["fit"]["logs"][0]["p_P_fit_percent"], delta=1e-6)
        del model["fit"]["valve_lag"]
        lag_free = pneumo.simulate_pressures(model, pneumo.read_log(LOGS[0]))
        self.assertGreater(np.max(np.abs(lag_free["p_P_model_Pa"] - q)), 100.0)

    def test_a_fitted_valve_lag_is_the_one_the_fit_figures_use(self):
        with scratch() as tmp:
            out = os.path.join(tmp, "model.json")
            r = pneumo.identify(LOGS[:1], initial=data("nominal_model.json"), valve_lag_ms="fit",
                                flows=[data("flow_bench_P.csv"), data("flow_bench_N.csv")],
                                output=out)
            with open(out) as f:
                model = json.load(f)
        self.assertEqual(r["status"], "converged")
        lag = r["fit"]["valve_lag"]
        self.assertTrue(lag["estimated"])
        self.assertAlmostEqual(lag["lag_s"], 0.002, delta=0.5e-3)  # the sample rig's spools
        # The figures are the model's with u through the fitted lag, as simulate_pressures runs it.
        trace = pneumo.simulate_pressures(model, pneumo.read_log(LOGS[0]))
        p, q = trace["p_P_Pa"], trace["p_P_model_Pa"]
        fit = 100 * (1 - np.linalg.norm(p - q) / np.linalg.norm(p - p.mean()))
        self.assertAlmostEqual(fit, r["fit"]["logs"][0]["p_P_fit_percent"], delta=1e-6)


if __name__ == "__main__":
    unittest.main()
