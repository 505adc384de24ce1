"""Confidence intervals of a mean: Student's t interval over independent episodes.

``mdrlbt eval`` reports, beside mean ± std, the 95 % interval of the mean,
``mean ± t(0.975, n - 1) · s / √n`` with ``s`` the sample standard deviation (ddof 1).
Episodes of one evaluation are independent draws (each from its own seed and index), so the
interval says how far the mean of ``n`` episodes may be from the mean over all placements.
It says nothing about training seeds: ``mdrlbt experiment`` bootstraps over those.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

Z_975 = 1.959963984540054
"""The standard normal's 97.5 % quantile."""
T_975 = (12.7062047, 4.3026527, 3.1824463, 2.7764451, 2.5705818,
         2.4469119, 2.3646243, 2.3060041, 2.2621572, 2.2281389,
         2.2009852, 2.1788128, 2.1603687, 2.1447867, 2.1314495,
         2.1199053, 2.1098155, 2.1009220, 2.0930241, 2.0859634,
         2.0796138, 2.0738731, 2.0686576, 2.0638986, 2.0595386,
         2.0555294, 2.0518305, 2.0484071, 2.0452296, 2.0422725)  # fmt: skip
"""Student's t 97.5 % quantiles for 1 to 30 degrees of freedom (tables)."""


def t_975(df: int) -> float:
    """Student's t 97.5 % quantile: tabled up to 30 degrees of freedom, above that the
    Cornish-Fisher expansion in 1/df (Abramowitz and Stegun 26.7.5; error below 1e-6)."""
    if df < 1:
        raise ValueError(f"degrees of freedom must be at least 1, got {df}")
    if df <= len(T_975):
        return T_975[df - 1]
    z = Z_975
    g1 = (z**3 + z) / 4
    g2 = (5 * z**5 + 16 * z**3 + 3 * z) / 96
    g3 = (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / 384
    g4 = (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / 92160
    return z + g1 / df + g2 / df**2 + g3 / df**3 + g4 / df**4


def mean_interval(values: npt.ArrayLike) -> tuple[float, float] | None:
    """The 95 % t interval of the mean of ``values``; ``None`` for fewer than two."""
    data = np.asarray(values, dtype=np.float64)
    if data.size < 2:
        return None
    mean = float(data.mean())
    half = t_975(data.size - 1) * float(data.std(ddof=1)) / math.sqrt(data.size)
    return mean - half, mean + half
