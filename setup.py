"""Build the optional C extension of the per-hold recursions (``lvctrl.sim._holds``).

Everything else is in ``pyproject.toml``.  The extension is optional: where no C compiler
is found the install goes on and :mod:`lvctrl.sim.kernels` uses numba instead.
"""

import os

from setuptools import Extension, setup

# no fused multiply-add contraction: the recursions keep the Python reference's rounding
ARGS = [] if os.name == "nt" else ["-O3", "-ffp-contract=off"]

setup(ext_modules=[Extension("lvctrl.sim._holds", ["src/lvctrl/sim/_holds.c"], extra_compile_args=ARGS,
                             optional=True)])
