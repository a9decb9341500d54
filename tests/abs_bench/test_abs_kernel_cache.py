"""The rig loop's numba cache follows the modules it inlines (vdlab.abs_bench.kernel_cache)."""

import os
from pathlib import Path

import vdlab.abs_bench.kernels as kernels
from vdlab.abs_bench.kernel_cache import drop_stale_cache, package_sources


def _touch(path: Path, mtime: float) -> Path:
    path.write_bytes(b"")
    os.utime(path, (mtime, mtime))
    return path


def test_an_index_older_than_a_dependency_is_dropped_a_newer_one_kept(tmp_path):
    module = _touch(tmp_path / "kernels.py", 1000.0)
    dependency = _touch(tmp_path / "ecu_kernels.py", 2000.0)
    (tmp_path / "__pycache__").mkdir()
    stale = _touch(tmp_path / "__pycache__" / "kernels.run_rig-134.py311.nbi", 1500.0)
    other = _touch(tmp_path / "__pycache__" / "ecu_kernels.ecu_cycle-1.py311.nbi", 1500.0)
    fresh = _touch(tmp_path / "__pycache__" / "kernels.control_pressure-9.py311.nbi", 2500.0)
    assert drop_stale_cache(module, [module, dependency]) == [stale]
    # another module's index and an index written after the edit stay
    assert not stale.exists() and other.exists() and fresh.exists()


def test_the_rig_loop_watches_the_ecu_and_the_tyre_kernels():
    sources = {path.name for path in package_sources(*_rig_packages())}
    assert {"ecu_kernels.py", "wheel_kernels.py", "pneumatics.py", "mf_kernels.py"} <= sources


def _rig_packages():
    package = Path(kernels.__file__).parent
    return package, package.parent / "tyres"
