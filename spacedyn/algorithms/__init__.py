"""Layer 2, the algorithms, each written once on scalars of any kind (floats, numpy batches, sympy, tape
variables, the sin/cos ring).

Kinematics (:mod:`.kinematics`), the recursive Newton-Euler method (:mod:`.newton_euler`), the composite
rigid bodies (:mod:`.crba`), the moving base of a free-floating robot (:mod:`.floating_base`), the regressor
(:mod:`.regressor`) and the symbolic derivation (:mod:`.symbolic`). Imports from the model and core layers.
"""
