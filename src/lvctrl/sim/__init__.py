"""The simulation wing: one stepping engine (exact zero-order-hold blocks) for the axial
and lateral vibration models, the verifier built on it, the ``solve_ivp`` reference and
the run metrics.

Imports the design, flight and model wings.
"""
