"""`pip install --no-build-isolation .` (offline) gives an importable package."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_pip_installs_the_built_package(tmp_path):
    pip = subprocess.run([sys.executable, "-m", "pip", "--version"], capture_output=True)
    if pip.returncode != 0:
        pytest.skip("pip is not installed (Debian's python3-pip)")
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-build-isolation",
                    "--no-deps", "--no-index", "--no-cache-dir", "--target", str(target), ROOT],
                   check=True, capture_output=True)
    env = dict(os.environ, PYTHONPATH=str(target))
    out = subprocess.run(
        [sys.executable, "-c",
         "import undulate; print(undulate.__file__); "
         "print(undulate.Model.preset('purcell-viscous').connection([0, 0])[1, 0])"],
        check=True, capture_output=True, text=True, cwd=tmp_path, env=env).stdout.split("\n")
    assert out[0].startswith(str(target))
    assert abs(float(out[1]) - 1 / 18) < 1e-9  # A_y1(0) of the Purcell swimmer, k = 2
