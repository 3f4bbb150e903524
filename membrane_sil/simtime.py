"""Sim time as integer nanoseconds, so step stamps are exact and identical on every run."""

from __future__ import annotations


def period_ns(period_s: float) -> int:
    ns = round(period_s * 1e9)
    if ns <= 0:
        raise ValueError(f"period {period_s} s is not positive")
    return ns


def split_ns(t_ns: int) -> tuple[int, int]:
    """(sec, nanosec) of a builtin_interfaces/Time."""
    return t_ns // 1_000_000_000, t_ns % 1_000_000_000


def join_ns(sec: int, nanosec: int) -> int:
    return sec * 1_000_000_000 + nanosec


def to_seconds(t_ns: int) -> float:
    return t_ns * 1e-9
