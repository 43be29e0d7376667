"""Tests of the core on every array library (the ``xp`` fixture)."""
