"""ADS-33E-PRF's Levels, as far as they can be given here: none yet.

A Level boundary's numbers may come only from a source read with its figure or table.
ADS-33E-PRF's bandwidth-phase delay charts (hover and low speed, pitch and roll, para
3.3.2.1) were not retrieved: only the document's title page and contents were
(../shared/notes/handling-qualities.md, section 1, [H1]); the values quoted elsewhere are
recalled, not read. So every figure is reported with ``level: null``, and this says why.
"""

#: Why no Level is predicted (the reports and ``heli hq --json`` carry it).
LEVELS_NOTE = ("no Level predicted: ADS-33E-PRF's bandwidth-phase delay boundaries (para "
               "3.3.2.1) were not read in the standard (only its title page and contents "
               "were retrieved, ../shared/notes/handling-qualities.md), and a boundary from "
               "memory is not one")
