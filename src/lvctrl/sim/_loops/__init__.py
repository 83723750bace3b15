"""The loops room: the loops a model offers the engine (axial, lateral, the nonlinear
force-limited law).  Private: the wing's face (:mod:`lvctrl.sim`) offers its names.

>>> from lvctrl.sim._loops.axial import AxialModel
>>> AxialModel.__name__
'AxialModel'
"""
