"""The package installs as the build put it together, offline: pip install --no-index
--no-build-isolation --no-deps build/python into a venv made with --system-site-packages (Debian's
numpy), then imports and runs from the venv alone."""
import os
import subprocess
import sys

from conftest import BIN


def test_pip_installs_the_built_package_offline(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run(
        ["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(venv)], check=True
    )
    pip = subprocess.run(
        [
            str(venv / "bin" / "pip"),
            "install",
            "--quiet",
            "--no-index",
            "--no-build-isolation",
            "--no-deps",
            os.path.join(BIN, "python"),
        ],
        capture_output=True,
        text=True,
    )
    assert pip.returncode == 0, pip.stdout + pip.stderr
    code = (
        "import gnbench; e = gnbench.make(depth=(32, 24)); o, i = e.reset(); "
        "o, r, te, tr, i = e.step([0.3, 0.0]); print(gnbench.__file__, gnbench.__version__, "
        "o['depth'].shape, i['step'])"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run = subprocess.run(
        [str(venv / "bin" / "python"), "-c", code],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    where, version, *rest = run.stdout.split()
    assert where.startswith(str(venv)), where
    import gnbench

    assert version == gnbench.__version__
    assert " ".join(rest) == "(1, 24, 32) 1"
