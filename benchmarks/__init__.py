"""posekit's benchmark harness: posekit against its peers, side by side, in one process.

Run from the repository root::

    python -m benchmarks            # everything; writes docs/benchmarks.md
    python -m benchmarks --quick    # small N, few rounds
    python -m benchmarks --only 'r2q,single/tr2*' --check

The peers come from the ``bench`` extra (``pip install -e ".[bench]"``); any that is not
installed is skipped with a line in the output. Modules: ``registry`` (libraries, cases,
checks), ``inputs``, ``floors_math`` and ``floors_numpy`` (the two floors),
``cases_single``, ``cases_se3`` and ``cases_batch`` (the cases), ``runner`` and ``timing``
(checking and timing), ``targets`` (the issue's targets), ``report`` and ``machine`` (the
Markdown report), ``cli`` (the command).
"""
