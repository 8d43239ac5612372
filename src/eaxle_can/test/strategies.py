"""Hypothesis strategies over the DBC's signals, shared by the eaxle_can tests."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from eaxle_can.codec import RANGE_TOLERANCE
from eaxle_can.dbc import FrameSpec, SignalSpec


def raw_range(s: SignalSpec) -> tuple[int, int]:
    """The raw values whose physical value lies in the signal's DBC range."""
    tol = abs(s.scale) * RANGE_TOLERANCE
    lo = math.ceil((s.minimum - tol - s.offset) / s.scale)
    hi = math.floor((s.maximum + tol - s.offset) / s.scale)
    return max(lo, s.raw_low), min(hi, s.raw_high)


def grid_value(s: SignalSpec) -> st.SearchStrategy[float]:
    """A physical value on the signal's raw grid, anywhere in its range (ends included)."""
    lo, hi = raw_range(s)
    return st.integers(lo, hi).map(lambda raw: raw * s.scale + s.offset)


def any_value(s: SignalSpec) -> st.SearchStrategy[float]:
    """Any finite physical value in the signal's range, off the raw grid too."""
    return st.floats(s.minimum, s.maximum, allow_nan=False)


def frame_values(frame: FrameSpec, grid: bool = True) -> st.SearchStrategy[list[float]]:
    """Values of every data signal of ``frame``."""
    make = grid_value if grid else any_value
    return st.tuples(*(make(s) for s in frame.data_signals)).map(list)


def tie_value(s: SignalSpec) -> st.SearchStrategy[float]:
    """A value half a raw step above a grid value: where rounding decides (exact ties at a power-of-two scale)."""
    lo, hi = raw_range(s)
    return st.integers(lo, max(lo, hi - 1)).map(lambda raw: (raw + 0.5) * s.scale + s.offset)


def outside_value(s: SignalSpec) -> st.SearchStrategy[float]:
    """A value the send path clamps: below or above the signal's range (infinities included), or NaN."""
    below = st.floats(max_value=s.minimum, exclude_max=True, allow_nan=False)
    above = st.floats(min_value=s.maximum, exclude_min=True, allow_nan=False)
    return st.one_of(below, above, st.just(math.nan))


def send_value(s: SignalSpec) -> st.SearchStrategy[float]:
    """Anything a node may hand the send path: on and off the grid, ties, the range ends, outside the range."""
    ends = st.sampled_from([s.minimum, s.maximum])
    return st.one_of(grid_value(s), any_value(s), tie_value(s), ends, outside_value(s))


def send_values(frame: FrameSpec) -> st.SearchStrategy[list[float]]:
    """Values of every data signal of ``frame`` as :func:`send_value` draws them."""
    return st.tuples(*(send_value(s) for s in frame.data_signals)).map(list)
