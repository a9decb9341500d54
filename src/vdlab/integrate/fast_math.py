"""The LLVM fast-math flags the marching kernels compile with.

Fused multiply-adds, reassociation (which lets LLVM vectorise sums and dot products),
reciprocals and sign-less zeros change results only at the level of rounding. Left out
on purpose: ``nnan`` and ``ninf``. A run that diverges must still show as NaN or infinity
(or beyond the divergence limit), so that the kernels' checks stop it and report it.
"""

FAST_MATH = {"contract", "reassoc", "nsz", "arcp"}
"""Flags for ``numba.njit(fastmath=...)`` (a set: numba takes no frozenset)."""
