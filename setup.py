"""Packages build/release/python/undulate (the compiled _core and the pure-Python package that
CMake put beside it) as the `undulate` distribution; see pyproject.toml and docs/python.md."""
import glob
import os
import re

from setuptools import Distribution, setup

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join("build", "release", "python", "undulate")
if not glob.glob(os.path.join(HERE, PACKAGE, "_core*.so")):
    raise SystemExit("undulate: build the release preset first (scripts/setup): no "
                     + PACKAGE + "/_core*.so")
with open(os.path.join(HERE, "CMakeLists.txt")) as handle:
    VERSION = re.search(r"project\(undulate VERSION ([0-9.]+)", handle.read()).group(1)


class BinaryDistribution(Distribution):
    """The wheel holds a compiled module: tag it for this interpreter and platform."""

    def has_ext_modules(self):
        return True


# setuptools' own build files go under build/pip, not into the source tree.
WORK = os.path.join("build", "pip")
os.makedirs(os.path.join(HERE, WORK), exist_ok=True)
setup(version=VERSION, packages=["undulate"], package_dir={"undulate": PACKAGE},
      package_data={"undulate": ["_core*.so", "*.pyi", "py.typed"]},
      distclass=BinaryDistribution, zip_safe=False,
      options={"build": {"build_base": WORK}, "egg_info": {"egg_base": WORK}})
