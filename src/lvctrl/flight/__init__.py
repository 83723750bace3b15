"""The flight wing: the gravity-turn ascent, the vibration environment and the orbit check.

Imports the model wing and :mod:`lvctrl.validation`.
"""
