"""Layer 0, core maths: nothing here knows what a robot is.

3-vectors of any scalar (:mod:`.vec3`), the recording tape (:mod:`.tape`), the sin/cos polynomial ring
(:mod:`.trigpoly`), whitelisted expressions (:mod:`.expressions`), exact numbers (:mod:`.exact`), how one call
evaluates (:mod:`.scalars`), safe file reading and atomic writing (:mod:`.safeio`) and the errors
(:mod:`.errors`). Imports nothing from spacedyn's other layers.
"""
