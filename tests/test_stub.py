"""The shipped type stub matches the native module (as pydantic-core checks its own)."""

import subprocess
import sys

import pytest


def test_stub_matches_native_module():
    pytest.importorskip("mypy")
    out = subprocess.run([sys.executable, "-m", "mypy.stubtest", "bimnav._bimnav"], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr


def test_py_typed_is_shipped():
    import importlib.resources

    assert importlib.resources.files("bimnav").joinpath("py.typed").is_file()
    assert importlib.resources.files("bimnav").joinpath("_bimnav.pyi").is_file()
