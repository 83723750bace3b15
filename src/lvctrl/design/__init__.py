"""The design wing: design files, the controller registry, controllers on python-control
and frozen-time analysis.

Imports the flight and model wings.
"""
