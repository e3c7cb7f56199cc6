"""Report generators: the paper comparisons (trim and linear), linear validation, flight validation."""
