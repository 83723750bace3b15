"""The verification room: the one function that flies a design (:mod:`.flying`), the verifier
on it, its results and verdicts, and the ``solve_ivp`` reference.  Private: the wing's face
(:mod:`lvctrl.sim`) offers its names.

>>> from lvctrl.sim._verification.flying import fly_seeds
>>> from lvctrl.sim import fly_seeds as face
>>> face is fly_seeds     # the face offers the room's function
True
"""
