"""Helpers shared by the tests: running LAMMPS (lmprun), packings, samples, run folders."""
