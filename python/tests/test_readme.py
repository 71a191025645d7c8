"""README.md's Python example runs as written (from a directory that has the repository's data/)
and writes its plot."""
import os
import re
import subprocess
import sys
import unittest

from support import SOURCE_DIR, scratch


def readme_example():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)
    return code


class ReadmeExample(unittest.TestCase):
    def test_runs_and_plots_the_fit(self):
        code = readme_example()
        with scratch() as d:
            os.symlink(os.path.join(SOURCE_DIR, "data"), os.path.join(d, "data"))
            env = dict(os.environ, MPLBACKEND="Agg")
            done = subprocess.run([sys.executable, "-c", code], cwd=d, env=env, text=True,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            self.assertEqual(done.returncode, 0, done.stderr)
            with open(os.path.join(d, "fit.png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        status, masses = done.stdout.strip().split(" ", 1)
        self.assertEqual(status, "converged")
        # What the README says it prints, and within 2 % of the rig's masses.
        self.assertIn("converged [16.94, 26.97, 47.39]", done.stdout)
        for found, true in zip(eval(masses), [17.0, 27.0, 47.0]):
            self.assertAlmostEqual(found, true, delta=0.02 * true)


if __name__ == "__main__":
    unittest.main()
