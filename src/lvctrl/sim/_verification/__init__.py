"""The verification room: the one function that flies a design (:mod:`.flying`), the verifier
on it, its results and verdicts, and the ``solve_ivp`` reference.  Private: the wing's face
(:mod:`lvctrl.sim`) offers its names."""
