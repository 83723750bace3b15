"""The model wing: the vehicle and its payload, mass properties, the axial and lateral
chains, frozen-time plants and tracked modes, and the thesis listings.

Imports only :mod:`lvctrl.validation` below it.
"""
