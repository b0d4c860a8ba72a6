"""What the CLI's figure scripts share (plot_analysis.py, plot_field.py): matplotlib on the Agg
backend, numpy, undulate.plot loaded from this source tree (python/undulate/plot.py, which needs
no compiled module), and a reader for undulate's CSV result files. A missing or broken matplotlib
or numpy ends the script with one line saying so."""
import importlib.util
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401  (fails here, with its own message, when broken)
    import numpy as np
except ImportError as missing:
    sys.exit("%s: needs Debian's python3-matplotlib and python3-numpy (%s)"
             % (os.path.basename(sys.argv[0]), missing))
except Exception as broken:  # an installed but failing matplotlib/numpy: say what failed
    sys.exit("%s: importing matplotlib/numpy failed: %s: %s"
             % (os.path.basename(sys.argv[0]), type(broken).__name__, broken))


def _load_plot():
    """python/undulate/plot.py of this source tree (it needs no compiled module)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "python",
                        "undulate", "plot.py")
    spec = importlib.util.spec_from_file_location("undulate_plot", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def read_table(path):
    """A CSV result file (comment lines skipped) as its column names and a 2-D array."""
    with open(path) as handle:
        lines = [line for line in handle if not line.startswith("#")]
    return lines[0].strip().split(","), np.genfromtxt(lines[1:], delimiter=",", ndmin=2)


plot = _load_plot()
