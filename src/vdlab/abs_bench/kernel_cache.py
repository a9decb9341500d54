"""Keep numba's on-disk cache of a kernel in step with the modules it inlines.

Numba keys a dispatcher's cache index on the source file that defines it (its time stamp
and size) only. The rig's time loop (:func:`vdlab.abs_bench.kernels.run_rig`) compiles the
ECU, the wheels and the tyre kernels of other modules into itself, so an edit to
``ecu_kernels.py`` alone would leave the cached loop running the old ECU. Before the
dispatcher loads its cache (at its first call), :func:`drop_stale_cache` removes the
index files of the defining module when a module it depends on is newer than them; numba
then compiles afresh and writes a new cache.
"""

from __future__ import annotations

from pathlib import Path


def drop_stale_cache(module_file: str | Path, dependencies: list[Path]) -> list[Path]:
    """Remove the numba cache index files (``__pycache__/<module>.*.nbi``) of the module
    in ``module_file`` that are older than any file in ``dependencies``.

    Returns the removed files. Only the default cache location next to the source is
    looked at (not ``NUMBA_CACHE_DIR``); files that cannot be removed are left alone (the
    cache is an optimisation: at worst it stays stale as before).
    """
    module_file = Path(module_file)
    cache_dir = module_file.parent / "__pycache__"
    if not cache_dir.is_dir():
        return []
    newest = max((path.stat().st_mtime for path in dependencies if path.exists()), default=0.0)
    removed = []
    for index in cache_dir.glob(f"{module_file.stem}.*.nbi"):
        try:
            if index.stat().st_mtime < newest:
                index.unlink()
                removed.append(index)
        except OSError:
            continue
    return removed


def package_sources(*packages: str | Path) -> list[Path]:
    """Every ``.py`` file directly in the given package directories."""
    return [path for package in packages for path in sorted(Path(package).glob("*.py"))]
