"""Physics-level helpers of the paper's Section 4 analyses: frequency responses and time-domain simulation."""
