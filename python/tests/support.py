"""Paths shared by the Python tests: the source tree's data/, the pneumo CLI, a scratch dir."""
import os
import subprocess
import tempfile

SOURCE_DIR = os.environ.get("PNEUMO_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
DATA = os.path.join(SOURCE_DIR, "data")
CLI = os.environ.get("PNEUMO_CLI", "pneumo")


def data(*parts):
    return os.path.join(DATA, *parts)


def scratch():
    """A fresh directory under TMPDIR (ctest sets it to the build tree's test-tmp)."""
    return tempfile.TemporaryDirectory(prefix="pneumo-python-test-")


def run_cli(*args):
    """Runs the pneumo CLI; returns (exit code, stdout)."""
    done = subprocess.run([CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return done.returncode, done.stdout
