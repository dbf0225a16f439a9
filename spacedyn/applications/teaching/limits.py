"""How much work a check may do and how much text its feedback may show.

The sizes above which sympy work is replaced by numeric comparison, the number of random points
of that comparison and its tolerances (relative, no unit), and how much of an answer is quoted.
"""

MAX_OPS = 3000          # entries (or differences) larger than this are compared numerically, not split by term
MAX_TERMS = 20000       # nor those whose expansion could have more terms than this ((a + b)**40, cos(90*q1))
MAX_SHOWN = 4           # differing entries described one by one, the rest counted
MAX_ITEMS = 3           # differing parts (or terms) of one entry described, the rest counted
MAX_SHOWN_CHARS = 40    # of a learner's text quoted in a message
MAX_REVEAL_CHARS = 4000
POINTS = 3              # random points of the numeric fallback
REL_SYMBOLIC = 1e-10    # expressions that agree this closely at every random point are equal
REL_NUMBER = 1e-13      # numbers (without atol) equal up to round-off, relative to the largest entry
