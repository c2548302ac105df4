//! The rigid-body longitudinal model of the vehicle (paper eq. 1-2).
