"""Layer 1, the model: the robot and its parts, read from a file, checked, written back.

:class:`~.robot.Robot` and its parts (:mod:`.parts`), the evaluated chain and its modified-DH frames
(:mod:`.chain`), a robot file read as a plain mapping (:mod:`.yamlfile`), the mapping turned into a Robot
(:mod:`.fields`, :mod:`.build`) and its physical checks (:mod:`.checks`), gravity presets (:mod:`.gravity`),
standard inertial parameters (:mod:`.inertial`), the shipped robots (:mod:`.load`) and saving (:mod:`.save`).
Imports only from :mod:`spacedyn.core`.
"""
