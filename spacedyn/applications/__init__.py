"""Layer 5, the applications: what the library answers with the numeric functions.

Motions (:mod:`.trajectory`), the task verdict and the heaviest payload (:mod:`.task`), simulation
(:mod:`.simulate`, :mod:`.simulate_floating`), design sweeps (:mod:`.sweep`), torques along one
joint's sweep and their peaks (:mod:`.analysis`), identification (:mod:`.identification`,
:mod:`.consistent`), URDF (:mod:`.urdf`), teaching (:mod:`.teaching`, :mod:`spacedyn.exercises`),
plots (:mod:`.plotting`), the 3D view (:mod:`.view`), the designer (:mod:`.designer`), the source
paper's case (:mod:`.paper`) and the independent Pinocchio reference (:mod:`.reference`).
Imports from the layers below.
"""
