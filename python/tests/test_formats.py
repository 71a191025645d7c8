"""Every format reads into a dict, writes back and reads again unchanged; bad input is refused."""
import json
import math
import os
import unittest

import numpy as np

import pneumo
from support import data, scratch


def data_rows(path):
    with open(path) as f:
        lines = [line for line in f if line.strip() and not line.startswith("#")]
    return len(lines) - 1  # the header


class JsonFormats(unittest.TestCase):
    def round_trip(self, kind, path):
        read = getattr(pneumo, "read_" + kind)
        write = getattr(pneumo, "write_" + kind)
        first = read(path)
        with scratch() as d:
            out = os.path.join(d, kind + ".json")
            write(out, first)
            self.assertEqual(read(out), first)
        return first

    def test_model_round_trips_and_has_the_rigs_geometry(self):
        m = self.round_trip("model", data("nominal_model.json"))
        self.assertEqual(m["schema"], "pneumo.model/1")
        # 32 mm bore, 20 mm rod (physics.md): the areas follow from the diameters.
        self.assertAlmostEqual(m["geometry"]["area_P_m2"], math.pi * 0.016 ** 2, delta=1e-8)
        self.assertAlmostEqual(m["geometry"]["area_N_m2"], math.pi * (0.016 ** 2 - 0.010 ** 2), delta=1e-8)
        with open(data("rig_default.json")) as f:
            self.assertEqual(m["mechanics"]["mass_kg"], json.load(f)["mass_kg"])

    def test_box_gains_trajectory_spec_and_rig_round_trip(self):
        box = self.round_trip("box", data("box_table1.json"))
        self.assertEqual((box["mass_rel"], box["dry_friction_rel"]), (0.5, 0.9))  # Table I
        self.assertEqual(box, pneumo.default_box())
        gains = self.round_trip("gains", data("gains_paper.json"))
        self.assertEqual(gains["controller"]["alpha_M"], 7000.0)
        trajectory = self.round_trip("trajectory", data("trajectory_paper.json"))
        self.assertEqual(len(trajectory["segments"]), 5)
        spec = self.round_trip("spec", data("spec_default.json"))
        # The built-in spec is the file's (its words aside).
        limits = lambda s: ([{k: v for k, v in r.items() if k != "why"} for r in s["rules"]], s["verdict"])
        self.assertEqual(limits(spec), limits(pneumo.default_spec()))
        rig = self.round_trip("rig", data("rig_default.json"))
        self.assertEqual(rig, pneumo.default_rig())

    def test_a_dict_that_breaks_the_format_is_refused_naming_the_field(self):
        m = pneumo.read_model(data("nominal_model.json"))
        m["mechanics"]["mass_kg"] = -3.0
        with scratch() as d:
            out = os.path.join(d, "bad.json")
            with self.assertRaises(pneumo.FormatError) as caught:
                pneumo.write_model(out, m)
            self.assertIn("/mechanics/mass_kg", str(caught.exception))
            self.assertFalse(os.path.exists(out))
        self.assertTrue(issubclass(pneumo.FormatError, ValueError))

    def test_a_malformed_file_names_the_file(self):
        with scratch() as d:
            path = os.path.join(d, "box.json")
            with open(path, "w") as f:
                f.write('{"schema": "pneumo.box/1", "mass_rel": "half"}')
            with self.assertRaises(pneumo.FormatError) as caught:
                pneumo.read_box(path)
            self.assertIn(path, str(caught.exception))


class CsvFormats(unittest.TestCase):
    def test_log_reads_as_arrays_and_round_trips_exactly(self):
        path = data("logs", "tracking_17kg.csv")
        log = pneumo.read_log(path)
        n = data_rows(path)
        for column in ("t_s", "u_V", "p_P_Pa", "p_N_Pa", "y_m"):
            self.assertIsInstance(log[column], np.ndarray)
            self.assertEqual(log[column].shape, (n,))
        self.assertEqual(log["mass_kg"], 17.0)
        self.assertEqual(log["sample_time_s"], 0.004)
        self.assertEqual(log["metadata"]["experiment"], "tracking")
        self.assertTrue(np.all(np.diff(log["t_s"]) > 0))
        with scratch() as d:
            out = os.path.join(d, "log.csv")
            pneumo.write_log(out, log)
            again = pneumo.read_log(out)
        for column in ("t_s", "u_V", "p_P_Pa", "p_N_Pa", "y_m", "v_m_s", "y_ref_m"):
            if log[column] is None:
                self.assertIsNone(again[column])
            else:
                np.testing.assert_array_equal(again[column], log[column])
        self.assertEqual(again["metadata"], log["metadata"])

    def test_log_units_are_converted_to_si(self):
        with scratch() as d:
            path = os.path.join(d, "units.csv")
            with open(path, "w") as f:
                f.write("# pneumo.log/1\n# sample_time_s: 0.004\n"
                        "t[ms],u[V],p_P[kPa],p_N[bar],y[mm]\n0,1.5,400,3.5,-12\n4,1.0,410,3.4,-11\n")
            log = pneumo.read_log(path)
        np.testing.assert_allclose(log["t_s"], [0.0, 0.004])
        np.testing.assert_allclose(log["p_P_Pa"], [4.0e5, 4.1e5])
        np.testing.assert_allclose(log["p_N_Pa"], [3.5e5, 3.4e5])
        np.testing.assert_allclose(log["y_m"], [-0.012, -0.011])

    def test_a_log_dict_with_time_going_back_is_refused(self):
        log = pneumo.read_log(data("logs", "tracking_17kg.csv"))
        log["t_s"][10] = log["t_s"][9] - 0.001
        with scratch() as d:
            out = os.path.join(d, "bad.csv")
            with self.assertRaises(pneumo.FormatError) as caught:
                pneumo.write_log(out, log)
            self.assertIn("'t'", str(caught.exception))
            self.assertFalse(os.path.exists(out))

    def test_a_log_dict_with_columns_of_different_lengths_is_refused(self):
        log = pneumo.read_log(data("logs", "tracking_17kg.csv"))
        log["u_V"] = log["u_V"][:-1]
        with scratch() as d:
            with self.assertRaises(ValueError):
                pneumo.write_log(os.path.join(d, "bad.csv"), log)

    def test_flow_round_trips(self):
        path = data("flow_bench_P.csv")
        flow = pneumo.read_flow(path)
        self.assertEqual(flow["u_V"].shape, (data_rows(path),))
        self.assertEqual(flow["metadata"]["valve"], "P")
        with scratch() as d:
            out = os.path.join(d, "flow.csv")
            pneumo.write_flow(out, flow)
            again = pneumo.read_flow(out)
        for column in ("u_V", "p_Pa", "qm_kg_per_s"):
            np.testing.assert_array_equal(again[column], flow[column])


if __name__ == "__main__":
    unittest.main()
