"""What the thesis publishes and how a simulation is held against it.

:mod:`.tables` holds every printed cell of Tables 2-9 and 13-19 (``data/published.csv``),
:mod:`.compare` matches the cells to simulated runs (``comparison.csv``), :mod:`.claims`
states the thesis's conclusions as statistics and :mod:`.evaluation` computes them from a
results folder. Below :mod:`npmdm_cli.report` (which draws and pages all of this) and
:mod:`npmdm_cli.calibration` (which fits to the cells).
"""
