# options
basis:
  k: 30
solver:
  name: ceres-lbfgs
lambda: 0.1
use_voting: no
