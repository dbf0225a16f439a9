"""The bounds every robot file is held to, checked before the work they bound.

Every input gets an answer in bounded time and memory: a file, a name or a value beyond these is
refused with a message naming the field, never read on.
"""

#: largest robot file read [bytes]: the shipped files are under 7 KiB, a 200-joint chain about 40 KiB
MAX_FILE_BYTES = 256 * 1024
#: most joints in one robot (serial arms have 3-7, snake arms a few dozen): the numeric mass matrix
#: of 100 joints compiles in about 10 s and 1.5 GB, and both grow with the square of the count
MAX_JOINTS = 100
#: most named parameters in one robot file
MAX_PARAMETERS = 1000
#: longest name, and longest description or source text [characters]
MAX_NAME_LENGTH, MAX_TEXT_LENGTH = 100, 20_000
#: largest magnitude of any field at the parameters' values, in SI units (m, rad, kg, kg m^2, m/s^2):
#: beyond it a value is a typo (the ISS weighs 4.2e5 kg), and products of such values overflow to inf
MAX_VALUE = 1e12
