"""The metrics room: the run metrics read off a record (RMS, PSD, shock spectra, stroke and
force) and the flight's records in time.  Private: the wing's face (:mod:`lvctrl.sim`) offers
its names."""
