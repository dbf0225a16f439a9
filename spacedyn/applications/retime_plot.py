"""Matplotlib figures of retiming: the phase plane of a :class:`~spacedyn.applications.retime.RetimedMotion`
and the fastest duration against the payload mass (:class:`~spacedyn.applications.retime.PayloadDurations`)."""

from __future__ import annotations

import numpy as np


def plot_phase(fast, ax=None):
    """sd against s: the maximum velocity curve (largest admissible path rate), the chosen profile, and
    its switch points marked with the joint and limit that bind after them. Returns the Axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.5))
    top = np.where(np.isfinite(fast.max_rate), fast.max_rate, np.nan)
    ax.plot(fast.s, top, "--", color="0.4", lw=1.2, label="maximum velocity curve")
    ax.plot(fast.s, fast.rate, "-", color="C0", lw=2, label=f"fastest profile ({fast.duration:.3g} s)")
    marks = [0] + list(fast.switches)
    for i in marks:
        ax.plot(fast.s[i], fast.rate[i], "o", color="C3", ms=5)
        ax.annotate(fast.binding[i], (fast.s[i], fast.rate[i]), textcoords="offset points", xytext=(4, -10),
                    fontsize=7, color="C3")
    length = "arc" if fast.path_unit == "arc" else "chord"
    ax.set_xlabel(f"path position s: joint-space {length} length [rad or m]")
    ax.set_ylabel(r"path rate $\dot s$ [(rad or m)/s]")
    finite = top[np.isfinite(top)]
    ceiling = max(float(np.max(fast.rate)) * 1.6, 1e-9)
    ax.set_ylim(0, 1.25 * min(float(finite.max()), ceiling) if finite.size else ceiling)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", fontsize=8, ncol=2)
    ax.set_title("phase plane: switch points marked with the limit that binds", fontsize=9)
    return ax


def plot_payload_durations(result, ax=None, label: str | None = None):
    """The fastest duration [s] against the payload mass [kg]; masses with no timing are left out
    (marked with a cross on the mass axis). Returns the Axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.5))
    ok = np.isfinite(result.durations)
    label = label or f"{result.robot_name}, {result.gravity_label}"
    ax.plot(result.masses[ok], result.durations[ok], "o-", label=label)
    if (~ok).any():
        ax.plot(result.masses[~ok], np.zeros((~ok).sum()), "x", color="C3", label="no timing holds the limits")
    ax.set_xlabel("payload mass [kg]")
    ax.set_ylabel("fastest duration [s]")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return ax
