"""Settings shared by every test: the Hypothesis profiles of the property tests.

``ci`` (the default) keeps the property tests to a few thousand examples in total, each
under a deadline, so the whole suite stays well inside CI's budget; ``thorough``
(``uv run pytest --hypothesis-profile=thorough``) runs twenty times as many for a long
hunt. The deadline is generous because the machines are shared: it catches a hang or a
run that spins for seconds, not a slow example.
"""

from datetime import timedelta

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    max_examples=100,
    deadline=timedelta(seconds=5),
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
settings.register_profile(
    "thorough",
    max_examples=2000,
    deadline=timedelta(seconds=5),
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile("ci")


def pytest_configure(config):
    """Fill numba's kernel cache before the tests (and their coverage tracer) start.

    Runs once, in the main process (not in the pytest-xdist workers), as two processes in
    parallel without coverage: see ``tests/warm_kernels.py``. A warm cache makes this a
    few seconds.
    """
    if hasattr(config, "workerinput") or config.option.collectonly:
        return
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    # The tests' vdlab commands never reach a daemon the developer started
    # (tests/cli/test_resident.py starts its own, in folders of its own).
    os.environ["VDLAB_RUNTIME_DIR"] = tempfile.mkdtemp(prefix="vdlab-test-run-")

    script = Path(__file__).with_name("warm_kernels.py")
    env = {k: v for k, v in os.environ.items() if not k.startswith("COV_CORE")}
    runs = [
        subprocess.Popen([sys.executable, str(script), group], env=env)
        for group in ("cornering", "other")
    ]
    for run in runs:
        if run.wait(timeout=900) != 0:  # the tests then compile what they need themselves
            print(f"tests/warm_kernels.py failed (exit {run.returncode}); going on without it")
