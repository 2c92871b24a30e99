"""Tests of the nonlinear consist (a package: its module names repeat those of tests/)."""
