"""Groups of (near-)degenerate modes and the parts that lead them, basis-independent.

A symmetric structure (the cube: six equal faces) has degenerate modes: any combination of a
group's shapes is a mode too, so "the face that leads mode 7" depends on an arbitrary basis.
Summed over a group, the parts' kinetic-energy shares do not (they are the trace of the part's
mass-weighted projector onto the group's eigenspace): a group is named by those sums.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Consecutive modes within this relative spacing form one group. The mesh breaks the cube's
#: symmetry slightly (its faces have different lattices: splits of 0.2-0.8 % measured at 12
#: cells where the shell FE reference gives exact triples).
GROUP_RTOL = 0.01
#: Frequencies below this (Hz) are rigid-body modes and free spins: one group.
RIGID_HZ = 0.1
#: A part leads a group when its share is at least this fraction of the largest part's.
LEAD_FRACTION = 0.5

_SIDES = ("side_x0", "side_x1", "side_z0", "side_z1")


@dataclass(frozen=True)
class ModeGroup:
    """Modes ``indices`` (0-based) with frequencies ``frequencies_hz``; ``shares`` {part: the
    group's mean kinetic-energy share}; ``label`` the leading part(s), which hold
    ``lead_share`` of the group's kinetic energy together."""

    indices: tuple[int, ...]
    frequencies_hz: tuple[float, ...]
    shares: dict[str, float]
    label: str
    lead_share: float


def group_indices(freqs_hz: np.ndarray, rtol: float = GROUP_RTOL) -> list[list[int]]:
    """Consecutive modes within ``rtol`` of the previous one (ascending frequencies); every
    mode below RIGID_HZ in one group."""
    groups: list[list[int]] = []
    for i, f in enumerate(np.asarray(freqs_hz, float)):
        if groups:
            prev = freqs_hz[groups[-1][-1]]
            rigid = f < RIGID_HZ and prev < RIGID_HZ
            if rigid or (prev >= RIGID_HZ and f - prev <= rtol * prev):
                groups[-1].append(i)
                continue
        groups.append([i])
    return groups


def leading_parts(shares: dict[str, float], fraction: float = LEAD_FRACTION) -> list[str]:
    """Parts holding at least ``fraction`` of the largest share."""
    if not shares:
        return []
    top = max(shares.values())
    return [p for p, v in shares.items() if v >= fraction * top]


def leading_label(lead: list[str]) -> str:
    """'+'-joined part names; the four side faces together as "4 sides", all six faces as
    "all faces"."""
    faces = set(_SIDES) | {"top", "bottom"}
    if set(lead) >= faces:
        rest = [p for p in lead if p not in faces]
        return "+".join(["all faces"] + rest)
    if set(lead) >= set(_SIDES):
        rest = [p for p in lead if p not in _SIDES]
        return "+".join(["4 sides"] + rest)
    return "+".join(lead)


def mode_groups(freqs_hz: np.ndarray, shares: dict[str, np.ndarray],
                rtol: float = GROUP_RTOL) -> list[ModeGroup]:
    """The groups of ``freqs_hz`` (ascending) with their mean part shares and labels.

    Args:
      freqs_hz: (n,) mode frequencies (Hz).
      shares: {part: (n,) kinetic-energy share of the part in each mode}.
    """
    out = []
    for idx in group_indices(freqs_hz, rtol):
        mean = {p: float(np.mean(v[idx])) for p, v in shares.items()}
        lead = leading_parts(mean)
        rigid = freqs_hz[idx[-1]] < RIGID_HZ
        out.append(ModeGroup(indices=tuple(idx),
                             frequencies_hz=tuple(float(freqs_hz[i]) for i in idx),
                             shares=mean,
                             label="rigid body / free spins" if rigid else leading_label(lead),
                             lead_share=min(1.0, sum(mean[p] for p in lead))))
    return out
