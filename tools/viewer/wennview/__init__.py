"""wennview: draws the figures of a wenn run file (docs/RUN_FILE.md).

Modules: runfile (reading and validating a run file), scenario (the /scenario text),
draw (styles, obstacles, robot footprints), figures, animation, dynamics and
coordination (several robots: /schedule) (the drawings).
Only runfile and scenario are imported before a run file has been validated, so a bad
input fails fast and without matplotlib's start-up cost.
"""
