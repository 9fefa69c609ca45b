"""Every public module of the package has a page in the API reference (docs/api/*.rst)."""

import os
import pkgutil
import re

import pytest

import minimax_track

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
API = os.path.join(ROOT, "docs", "api")


def test_every_public_module_is_documented():
    if not os.path.isdir(API):
        pytest.skip("docs/ not available (installed package only)")
    documented = set()
    for name in os.listdir(API):
        with open(os.path.join(API, name), encoding="utf-8") as fh:
            documented |= set(re.findall(r"automodule:: (\S+)", fh.read()))
    public = set()
    for info in pkgutil.walk_packages(minimax_track.__path__, "minimax_track."):
        parts = info.name.split(".")
        if any(p.startswith("_") for p in parts[1:]) or parts[1] in ("cli",):
            continue
        public.add(info.name)

    def covered(name):  # documented itself, inside a documented package, or a package
        return any(name == d or name.startswith(d + ".") or d.startswith(name + ".")
                   for d in documented)  # whose modules are documented

    missing = sorted(n for n in public if not covered(n))
    assert not missing, f"public modules without an API page: {missing}"
