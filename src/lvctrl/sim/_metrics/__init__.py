"""The metrics room: the run metrics read off a record (RMS, PSD, shock spectra, stroke and
force) and the flight's records in time.  Private: the wing's face (:mod:`lvctrl.sim`) offers
its names.

>>> import numpy as np
>>> from lvctrl.sim._metrics.metrics import rmsg
>>> float(rmsg(np.array([3.0, -3.0, 3.0, -3.0])))   # a square wave's RMS: its amplitude
3.0
"""
