"""The engine room: one stepping engine (exact zero-order-hold blocks), its kernels (C, numba,
Python, agreeing to the last bit), the loop matrices a model hands it, its options, its noise
samples and the records it writes.  Private: the wing's face (:mod:`lvctrl.sim`) offers its
names.

>>> from lvctrl.sim._engine import kernels
>>> kernels.BACKEND in ("c", "numba", "python")   # the recursion that runs here
True
"""
