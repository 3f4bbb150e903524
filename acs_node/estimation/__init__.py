"""On-board attitude and orbit knowledge (issue 4): multiplicative EKF, dipole field model, GPS orbit.

Flight software: never imports sim_node and never sees truth. See docs/estimator.md.
"""

from acs_node.estimation.estimator import AttitudeEstimator, default_params

__all__ = ["AttitudeEstimator", "default_params"]
