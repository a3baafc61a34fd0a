"""Calibration of the simulated machine to published cells (``npmdm calibrate``).

The pipeline: :mod:`.config` (what a calibration YAML declares) -> :mod:`.protocol` (which
published cells may be fitted, which are held out) -> :mod:`.objective` (a parameter vector
-> runs through the study executors -> cells -> residuals) -> :mod:`.optimise` (scipy
least_squares multi-start or differential_evolution, identifiability) -> :mod:`.output`
(``calibration.json``, the fitted-vs-published plot, the overlay: a machine model in two
parts, plant and implementation). :mod:`.registry`: the models shipped in ``overlays/``,
``--model`` and ``npmdm models``.
"""
