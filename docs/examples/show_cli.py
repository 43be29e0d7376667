"""
The command line
================

``posekit show TERM...`` prints a pose, written as a chain of terms composed left to right,
in every representation, with a note at or near each singularity. Here it runs through
:func:`posekit.cli.main`, the function behind the ``posekit`` command; in a shell type
``posekit show transl 1 2 3 rpy 10 20 30 --deg``.
"""

from posekit.cli import main

main(["show", "transl", "1", "2", "3", "rpy", "10", "20", "30", "--deg"])

# %%
# Gimbal lock of ZYZ Euler angles (theta = 0) gets a note:
main(["show", "eul", "30", "0", "20", "--deg"])

# %%
# JSON for scripts, from the same pose:
main(["show", "quat", "0.7071068", "0", "0", "0.7071068", "--json"])
