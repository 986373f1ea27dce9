"""Physics and problems of the HMDV bridge-network suspension (SI units throughout).

Nothing here imports from :mod:`solvers` or :mod:`studies`.
"""
