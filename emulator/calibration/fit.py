"""Fit the per-class linear cost model of one routine to measured clocks.

``routine clocks ≈ coef[class, 0] + Σ coef[class, 1 + i] · f_i`` with the class and
features of :mod:`emulator.formats.ieee32.features`.  Each class is fitted by least
squares on its own samples (the minimum-norm solution when a class does not
exercise every feature); coefficients are rounded to 1e-4 so that a
regeneration writes the same table on every machine.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from emulator.formats.ieee32.features import N_CLASSES, N_FEATURES, features

__all__ = ["feature_matrix", "fit_classes", "predict"]


@njit(cache=True)
def _features_into(opcode, a, b, cls, x):
    for i in range(a.shape[0]):
        f = features(opcode, a[i], b[i])
        cls[i] = f[0]
        x[i, 0] = 1.0
        x[i, 1] = f[1]
        x[i, 2] = f[2]
        x[i, 3] = f[3]
        x[i, 4] = f[4]
        x[i, 5] = f[5]
        x[i, 6] = f[6]
        x[i, 7] = f[7]
        x[i, 8] = f[8]
        x[i, 9] = f[9]
        x[i, 10] = f[10]


def feature_matrix(opcode: int, a, b) -> tuple[np.ndarray, np.ndarray]:
    """(class per sample, design matrix with a leading column of ones)."""
    a = np.asarray(a, np.int64)
    b = np.asarray(b, np.int64)
    cls = np.zeros(len(a), np.int64)
    x = np.zeros((len(a), 1 + N_FEATURES), np.float64)
    _features_into(opcode, a, b, cls, x)
    return cls, x


def fit_classes(opcode: int, a, b, clocks) -> tuple[np.ndarray, list[dict]]:
    """Coefficients ``(N_CLASSES, 1 + N_FEATURES)`` and per-class statistics."""
    cls, x = feature_matrix(opcode, a, b)
    y = np.asarray(clocks, np.float64)
    coef = np.zeros((N_CLASSES, 1 + N_FEATURES))
    stats = []
    for c in range(N_CLASSES):
        sel = cls == c
        n = int(sel.sum())
        if n == 0:
            continue
        sol, *_ = np.linalg.lstsq(x[sel], y[sel], rcond=None)
        coef[c] = np.round(sol, 4) + 0.0  # + 0.0: no -0.0 in the table
        err = np.abs(x[sel] @ coef[c] - y[sel])
        stats.append({"class": c, "n": n, "mean": round(float(y[sel].mean()), 3),
                      "min": int(y[sel].min()), "max": int(y[sel].max()),
                      "max_abs_error": round(float(err.max()), 3)})
    if np.any(cls < 0) or np.any(cls >= N_CLASSES):
        raise ValueError(f"opcode {opcode}: feature class out of range")
    return coef, stats


def predict(opcode: int, coef: np.ndarray, a, b) -> np.ndarray:
    """Predicted routine clocks (float) for the pairs ``a``, ``b``."""
    cls, x = feature_matrix(opcode, a, b)
    return np.einsum("ij,ij->i", x, coef[cls])
