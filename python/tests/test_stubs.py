"""The type stubs match the engine (every parameter and output, written by
python/write_stubs.py), and every public name has its documentation."""

from __future__ import annotations

import subprocess
import sys

import tipoff
from conftest import REPO


def test_the_stubs_are_the_engines():
    out = subprocess.run([sys.executable, str(REPO / "python" / "write_stubs.py"), "--check"])
    assert out.returncode == 0, "python/tipoff/__init__.pyi is stale: run python/write_stubs.py"
    stub = (REPO / "python" / "tipoff" / "__init__.pyi").read_text()
    for name in tipoff.OUTPUTS:
        assert f"    {name}: " in stub, name
    for name in tipoff.Params().to_dict():
        assert f"    {name}: " in stub, name
    for name in tipoff.__all__:
        assert f"{name}" in stub, name


def test_every_public_name_is_documented():
    for name in tipoff.__all__:
        obj = getattr(tipoff, name)
        if name == "OUTPUTS":
            continue
        assert obj.__doc__ and len(obj.__doc__) > 40, name
    for meth in ("replace", "to_dict", "from_dict", "case1", "case2", "case3"):
        assert getattr(tipoff.Params, meth).__doc__, meth
    assert "OutOfRegime" in tipoff.takeoff.__doc__ and "bit for bit" in tipoff.takeoff.__doc__
    assert "DataFrame" in tipoff.takeoff_many.__doc__
    assert "sweep run" in tipoff.run_study.__doc__
