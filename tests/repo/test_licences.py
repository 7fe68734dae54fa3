"""Licences: the package says "MIT AND MPL-2.0" (front/lalr.py is adapted from Lark's MPL-2.0 standalone parser),
ships LICENSE, NOTICE and the MPL text in the wheel and the sdist, and leaves the test corpora (their own
licences) out of both."""
import subprocess
import sys
import tarfile
import zipfile

import pytest

from helpers import REPO

import fxtool

LICENCE_FILES = {"LICENSE", "NOTICE", "LICENSES/MPL-2.0.txt"}


@pytest.fixture(scope="module")
def dists(tmp_path_factory):
    """(wheel, sdist) as built from the working tree by setuptools' PEP 517 backend."""
    out = tmp_path_factory.mktemp("dists")
    # (the backend rewrites sys.argv, so the folder is read first)
    code = ("import sys, pathlib; from setuptools import build_meta as b; d = sys.argv[1]; "
            "w = b.build_wheel(d); s = b.build_sdist(d); pathlib.Path(d, 'names').write_text(w + '\\n' + s)")
    r = subprocess.run([sys.executable, "-c", code, str(out)], cwd=REPO, capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    wheel_name, sdist_name = (out / "names").read_text().split("\n")
    return out / wheel_name, out / sdist_name


def test_the_wheel_carries_the_licence_expression_and_files(dists):
    wheel = zipfile.ZipFile(dists[0])
    info = f"fxtool-{fxtool.__version__}.dist-info"
    meta = wheel.read(f"{info}/METADATA").decode()
    assert "License-Expression: MIT AND MPL-2.0" in meta.splitlines()
    names = set(wheel.namelist())
    assert {f"{info}/licenses/{f}" for f in LICENCE_FILES} <= names
    assert "Mozilla Public License Version 2.0" in wheel.read(f"{info}/licenses/LICENSES/MPL-2.0.txt").decode()
    assert "MIT License" in wheel.read(f"{info}/licenses/LICENSE").decode()


def test_the_sdist_carries_the_licence_files(dists):
    with tarfile.open(dists[1]) as sdist:
        names = {n.split("/", 1)[1] for n in sdist.getnames() if "/" in n}
    assert LICENCE_FILES <= names


@pytest.mark.parametrize("kind", ["wheel", "sdist"])
def test_the_test_corpora_stay_out_of_the_package(dists, kind):
    if kind == "wheel":
        names = zipfile.ZipFile(dists[0]).namelist()
    else:
        with tarfile.open(dists[1]) as sdist:
            names = sdist.getnames()
    assert names, "an empty archive would pass the checks below"
    assert [n for n in names if "corpus" in n or "conformance" in n or n.endswith((".fx", ".fxh"))] == []
    assert [n for n in names if "NVIDIA" in n or "LICENSE.txt" in n or "COPYING" in n] == []


def test_the_adapted_parser_runtime_carries_its_notice():
    head = (REPO / "src" / "fxtool" / "front" / "lalr.py").read_text()[:2000]
    assert "Mozilla Public License, v. 2.0" in head
    assert "src/fxtool/front/lalr.py" in (REPO / "NOTICE").read_text()
