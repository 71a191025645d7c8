#!/usr/bin/env python3
"""scripts/readme-examples.py can fail: README fragments whose commands print known text (echo,
printf), checked with --readme. Usage: checker_test.py BUILD_DIR (the programs' build tree)."""

import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "readme-examples.py")
BUILD = None

# Prints exactly this line; 12.5 s is a wall time (", N s" ending the line).
LINE = "max |e| 0.8380 mm over 1141 samples, RMS 2.5e-04 m, rate 4.143 V, 12.5 s"


def fragment(expected, command=f"echo '{LINE}'", options=""):
    marker = f"<!-- example: numbers\n{options}-->" if options else "<!-- example: numbers -->"
    return f"Some prose.\n\n{marker}\n```\n$ {command}\n{expected}\n```\n\nMore prose.\n"


class Checker(unittest.TestCase):
    def run_checker(self, text, *args):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "README.md")
            with open(path, "w") as f:
                f.write(text)
            r = subprocess.run([sys.executable, SCRIPT, *args, "--build", BUILD, "--readme", path],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            with open(path) as f:
                after = f.read()
            leftovers = [n for n in os.listdir(d) if n != "README.md"]
        self.assertEqual(leftovers, [], "no temporary file left beside the README")
        return r.returncode, r.stdout, after

    def check(self, text, options=""):
        return self.run_checker(text, "--check")[:2]

    def test_the_same_output_passes(self):
        code, out = self.check(fragment(LINE))
        self.assertEqual(code, 0, out)
        self.assertIn("ok    numbers", out)

    def test_a_number_beyond_the_tolerance_fails_with_a_diff(self):
        # 0.8400 against 0.8380: 2.4e-3 relative, beyond 1e-3 plus half a unit of the 4th decimal
        code, out = self.check(fragment(LINE.replace("0.8380", "0.8400")))
        self.assertEqual(code, 1, out)
        self.assertIn("FAIL  numbers (README line 4)", out)
        self.assertIn("-max |e| 0.8400 mm", out)
        self.assertIn("+max |e| 0.8380 mm", out)

    def test_numbers_within_the_tolerance_pass(self):
        # 0.8385: 6e-4 relative; 2.5e-4 printed 2.51e-04 (4e-3 relative, but within half a unit
        # of the README's last digit, 5e-6, plus half of the output's, 5e-7, plus 1e-3 relative)
        near = LINE.replace("0.8380", "0.8385").replace("2.5e-04", "2.502e-04")
        code, out = self.check(fragment(near))
        self.assertEqual(code, 0, out)

    def test_a_stated_tolerance_is_the_block_s(self):
        near = LINE.replace("0.8380", "0.8385")
        code, out = self.check(fragment(near, options="rtol: 1e-4\n"))
        self.assertEqual(code, 1, out)

    def test_a_count_off_by_one_fails(self):
        code, out = self.check(fragment(LINE.replace("1141", "1142")))
        self.assertEqual(code, 1, out)

    def test_a_changed_word_fails(self):
        code, out = self.check(fragment(LINE.replace("samples", "sample")))
        self.assertEqual(code, 1, out)
        self.assertIn("+max |e| 0.8380 mm over 1141 samples", out)

    def test_wall_times_are_ignored_other_seconds_are_not(self):
        code, out = self.check(fragment(LINE.replace("12.5 s", "99.9 s")))
        self.assertEqual(code, 0, out)
        # a sample time is a number: 0.004 against 0.006 is two units of its last digit (one is
        # the rounding of the two printed values: a number is only as exact as its last digit)
        sample_time = "1141 samples at 0.004 s"
        code, out = self.check(fragment("1141 samples at 0.006 s", command=f"echo '{sample_time}'"))
        self.assertEqual(code, 1, out)
        code, out = self.check(fragment("1141 samples at 0.005 s", command=f"echo '{sample_time}'"))
        self.assertEqual(code, 0, out)

    def test_hex_digests_are_text(self):
        code, out = self.check(fragment("sha256 9db4547e", command="echo sha256 9db4548e"))
        self.assertEqual(code, 1, out)

    def test_the_exit_code_is_checked(self):
        code, out = self.check(fragment("x", command="echo x; exit 3      # exit 3"))
        self.assertEqual(code, 0, out)
        code, out = self.check(fragment("x", command="echo x; exit 3"))
        self.assertEqual(code, 1, out)
        self.assertIn("exited 3, the README says 0", out)

    def test_an_elision_stands_for_any_lines_but_not_for_a_wrong_one(self):
        command = "printf 'a\\nb 1\\nc\\nd\\n'"
        self.assertEqual(self.check(fragment("a\n...\nd", command=command))[0], 0)
        self.assertEqual(self.check(fragment("a\nb 1\n...   (the rest)", command=command))[0], 0)
        self.assertEqual(self.check(fragment("a\nb 2\n...", command=command))[0], 1)
        self.assertEqual(self.check(fragment("a\n...\ne", command=command))[0], 1)

    def test_vary_accepts_other_text_of_the_same_shape(self):
        options = "vary: key [0-9a-f]{4}\n"
        self.assertEqual(self.check(fragment("key 12ab", command="echo key 9f0e", options=options))[0], 0)
        self.assertEqual(self.check(fragment("key 12ab", command="echo key 9f0", options=options))[0], 1)

    def test_the_programs_of_the_build_are_on_path(self):
        command = "command -v pneumo pneumo-rig pneumo-run | wc -l"
        self.assertEqual(self.check(fragment("3", command=command))[0], 0)

    def test_an_unmarked_example_block_is_an_error(self):
        code, out = self.check(f"```\n$ echo x\nx\n```\n")
        self.assertEqual(code, 2, out)
        self.assertIn("without an `<!-- example: NAME -->` line", out)

    def test_update_rewrites_what_changed_and_keeps_the_rest(self):
        command = "printf 'a 1.0000\\nb, 12.5 s\\nc\\nd 7\\n'"
        text = fragment("a 1.0001\nb, 3.0 s\n...\nd 6", command=command)
        code, out, after = self.run_checker(text, "--update")
        self.assertEqual(code, 0, out)
        # a 1.0001 is within tolerance and b's wall time is ignored (both kept as written), the
        # elision is kept (it stands for c), d 6 is now d 7
        self.assertEqual(after, text.replace("d 6", "d 7"))
        code, out, _ = self.run_checker(after, "--check")
        self.assertEqual(code, 0, out)
        code, out, refreshed = self.run_checker(after, "--update", "--refresh")
        self.assertEqual(refreshed, fragment("a 1.0000\nb, 12.5 s\n...\nd 7", command=command))

    def test_update_puts_new_lines_in_rather_than_let_an_elision_swallow_matching_ones(self):
        command = "printf '\\nh1\\na\\n\\nh2\\nn1\\nn2\\nz\\n'"
        code, out, after = self.run_checker(fragment("h1\n...\n\nh2\nz", command=command), "--update")
        self.assertEqual(code, 0, out)
        self.assertEqual(after, fragment("\nh1\n...\n\nh2\nn1\nn2\nz", command=command))

    def test_update_leaves_the_readme_as_it_was_when_a_setup_fails(self):
        text = fragment("x", command="echo y", options="setup: false\n")
        code, out, after = self.run_checker(text, "--update")
        self.assertEqual(code, 1, out)
        self.assertEqual(after, text)


if __name__ == "__main__":
    BUILD = sys.argv.pop(1)
    unittest.main()
