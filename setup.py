"""Build the optional C extension of the per-hold recursions (``lvctrl.sim._engine._holds``).

Everything else is in ``pyproject.toml``.  The extension is optional: where no C compiler
is found the install goes on and :mod:`lvctrl.sim._engine.kernels` uses numba instead.

The recursion's loops are all of the ``y[i] += c[i] * a`` form, so they vectorise without
reordering a sum, with fused multiply-add contraction off so that the rounding stays the
Python reference's.  ``-fno-wrapv`` undoes the interpreter's own ``-fwrapv`` (in Python's
CFLAGS), which kept the compiler from vectorising loops over ``int`` indices; the extension
is compiled for the installing machine's vector units (``-march=native``) when the compiler
accepts it.  A warm axial verify on a new seed (pid_32hz 0-90 s, design + baseline, one BLAS
thread, an AVX-512 machine): 0.100 s with Python's flags, 0.078 s with ``-fno-wrapv``,
0.072 s with ``-march=native`` too (an older kernel; the register tiles of today's are built
only where the compiler targets AVX-512, see ``_holds.c``).  Set ``LVCTRL_PORTABLE_BUILD=1`` to build for the
baseline instruction set (a wheel to copy to other machines).
"""

import os
import tempfile

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

# no fused multiply-add contraction: the recursions keep the Python reference's rounding
ARGS = [] if os.name == "nt" else ["-O3", "-ffp-contract=off", "-fno-wrapv"]
NATIVE = "-march=native"


def _accepts(compiler, flag: str) -> bool:
    """Whether ``compiler`` compiles a trivial C file with ``flag``."""
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "probe.c")
        with open(src, "w") as fh:
            fh.write("int main(void) { return 0; }\n")
        try:
            compiler.compile([src], output_dir=tmp, extra_postargs=[flag])
        except Exception:  # any compiler error: the flag is not for this compiler
            return False
    return True


class BuildExt(build_ext):
    def build_extensions(self):
        if os.name != "nt" and not os.environ.get("LVCTRL_PORTABLE_BUILD") and _accepts(self.compiler, NATIVE):
            for ext in self.extensions:
                ext.extra_compile_args = list(ext.extra_compile_args) + [NATIVE]
        super().build_extensions()


setup(ext_modules=[Extension("lvctrl.sim._engine._holds", ["src/lvctrl/sim/_engine/_holds.c"], extra_compile_args=ARGS,
                             optional=True)],
      cmdclass={"build_ext": BuildExt})
