"""@record classes (fxtool.record) behave as the dataclasses they declare, and record_methods.py is up to date.

Every @record class of every fxtool module is made twice, in two processes: once as shipped (precompiled methods)
and once by `dataclasses` itself (the generated table emptied, so every class falls back); the signatures,
reprs, equality, hashing, frozenness, slots and pickling of instances must be the same."""
import json
import os
import subprocess
import sys

from helpers import REPO

FINGERPRINT = r"""
import dataclasses, importlib, inspect, json, pickle, pkgutil, sys, types
if sys.argv[1] == "dataclasses":  # an empty table, in place before the first class is made
    sys.modules["fxtool.record_methods"] = types.ModuleType("fxtool.record_methods")
    sys.modules["fxtool.record_methods"].METHODS = {}
import fxtool
from fxtool import record
for m in pkgutil.walk_packages(fxtool.__path__, "fxtool."):
    if not m.name.endswith("__main__"):
        importlib.import_module(m.name)
classes = {}
for name, mod in sorted(sys.modules.items()):
    if name.startswith("fxtool"):
        for v in vars(mod).values():
            if isinstance(v, type) and "__record_fields__" in v.__dict__ and v.__module__ == name:
                classes[f"{name}.{v.__qualname__}"] = v

def attempt(fn):
    try:
        return ["ok", fn()]
    except Exception as e:  # the same failure on both sides is the same behaviour
        return ["raises", type(e).__name__]

out = {"fallbacks": record.FALLBACKS, "classes": {}}
for key, cls in classes.items():
    sig = inspect.signature(cls)
    params = [(p.name, p.kind.name, "none" if p.default is p.empty else
               "factory" if p.default is record.MISSING or repr(p.default) == "<factory>"
               else repr(p.default)) for p in sig.parameters.values()]
    required = [p for p in sig.parameters.values() if p.default is p.empty]
    make = lambda: cls(*[i + 1 for i in range(len(required))])
    a = attempt(make)
    slots = cls.__dict__.get("__slots__")
    if slots is not None:  # Python 3.10's dataclasses repeat a base class's slots; 3.11+ and records do not
        inherited = {n for b in cls.__mro__[1:] for n in b.__dict__.get("__slots__", ())}
        slots = [n for n in slots if n not in inherited]
    info = {"params": params, "made": a[0], "slots": slots,
            "match_args": list(cls.__match_args__), "hash_none": cls.__hash__ is None,
            "fields": [f.name for f in dataclasses.fields(cls)], "is_dataclass": dataclasses.is_dataclass(cls)}
    if a[0] == "ok":
        x, y = make(), make()
        info["repr"] = attempt(lambda: repr(x))
        info["eq"] = attempt(lambda: x == y)
        info["self_eq"] = attempt(lambda: x == x)
        info["hash_same"] = attempt(lambda: hash(x) == hash(y))
        info["has_dict"] = hasattr(x, "__dict__")
        first = next(iter(cls.__record_fields__), None)
        info["setattr"] = attempt(lambda: setattr(x, first, 7) if first else None)
        info["delattr"] = attempt(lambda: delattr(y, first) if first else None)
        z = make()
        info["pickle"] = attempt(lambda: repr(pickle.loads(pickle.dumps(z))))
        info["replace"] = attempt(lambda: repr(record.replace(make())) == repr(make()))
    out["classes"][key] = info
print(json.dumps(out, sort_keys=True))
"""


def _fingerprint(mode: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(REPO / "src"))
    r = subprocess.run([sys.executable, "-c", FINGERPRINT, mode], capture_output=True, text=True, env=env,
                       timeout=300, cwd=REPO)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_records_behave_as_dataclasses():
    shipped, reference = _fingerprint("record"), _fingerprint("dataclasses")
    assert shipped["fallbacks"] == [], "record_methods.py is out of date: run python tools/gen_records.py"
    assert len(reference["fallbacks"]) == len(reference["classes"]) > 80  # the reference really is dataclasses
    assert shipped["classes"].keys() == reference["classes"].keys()
    made = 0
    for key, ours in shipped["classes"].items():
        assert ours == reference["classes"][key], key
        made += ours["made"] == "ok"
    assert made > 60  # most classes were really instantiated, not only compared by signature


def test_generated_methods_are_up_to_date():
    r = subprocess.run([sys.executable, str(REPO / "tools" / "gen_records.py"), "--check"], capture_output=True,
                       text=True, timeout=300, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr


def test_a_stale_or_missing_entry_falls_back_to_dataclasses(monkeypatch):
    """A class whose declaration no longer matches its generated entry, or that has none, is still a correct
    dataclass (made by dataclasses, listed in FALLBACKS); the stale entry's methods are never used."""
    import dataclasses

    from fxtool import record, record_methods
    here = f"{__name__}.test_a_stale_or_missing_entry_falls_back_to_dataclasses.<locals>"
    key = f"{here}.Point"
    monkeypatch.setitem(record_methods.METHODS, key, (("a stale spec",), None))
    monkeypatch.setattr(record, "FALLBACKS", [])

    @record.record(frozen=True, slots=True)
    class Point:
        x: int
        y: int = 0
        tags: tuple = record.field(default_factory=tuple, repr=False)

    @record.record
    class Unlisted:
        a: int

    assert record.FALLBACKS == [key, f"{here}.Unlisted"]
    assert dataclasses.is_dataclass(Point) and "__dict__" not in dir(Point(1))
    p = Point(1, 2)
    assert p == Point(1, 2) and p != Point(1, 3) and hash(p) == hash(Point(1, 2)) and p.tags == ()
    assert repr(p).endswith("Point(x=1, y=2)")
    try:
        p.x = 5
    except AttributeError:
        pass
    else:
        raise AssertionError("a frozen record accepted an assignment")
    assert record.replace(p, y=9) == Point(1, 9) and Unlisted(3) == Unlisted(3)
