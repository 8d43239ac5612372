"""What every package's tests share (pytest loads this first, from the repository root)."""

from __future__ import annotations

import signal

from hypothesis import settings

# Tests assert behaviour, never wall time (the benchmarks measure it): no per-example deadline,
# which a loaded machine or an example that compiles (a CDR serializer, a numba kernel) exceeds.
settings.register_profile("eaxle", deadline=None)
settings.load_profile("eaxle")

# Tests send SIGINT to the programs they start (Ctrl-C at start-up, `kill -INT` of a launch). A
# runner started in the background by a shell without job control has SIGINT ignored, and every
# program it starts would inherit that: give the test processes (and so their children) Python's
# usual Ctrl-C.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)
