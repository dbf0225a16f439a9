"""Layer 3, the backends: how the recorded algorithms become running code.

The compiled C backend (:mod:`.compiled`) and the code printers for Python, C and Octave (:mod:`.codegen`).
Imports from the algorithms, model and core layers.
"""
