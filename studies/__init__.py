"""Studies: compositions of :mod:`formulations` and :mod:`solvers` into tables, figures and reports."""
