"""Measured logs in: read a test-bench trace, report its metrics, identify its friction.

* :mod:`~npmdm_cli.logs.reader` - CSV log to SI arrays (column mapping, units, checks);
* :mod:`~npmdm_cli.logs.export` - a simulated run's trace (``traces/<key>.npz``) as CSV;
* :mod:`~npmdm_cli.logs.commands` - what ``npmdm metrics``, ``npmdm identify friction``
  and ``npmdm export-trace`` do.
"""
