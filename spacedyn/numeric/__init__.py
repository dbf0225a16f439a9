"""Layer 4, the numeric functions users call: fixed-base dynamics (:mod:`.fixed`), free-floating dynamics
and kinematics (:mod:`.floating`), the regressor and base parameters (:mod:`.regressor`), each one
recorded tape run on the Python tape or compiled code. Imports from the layers below.
"""
