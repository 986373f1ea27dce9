"""The physical model: vehicle (Table 1), road (Eq. 14), netlists, the loop circuit and the quarter car."""
