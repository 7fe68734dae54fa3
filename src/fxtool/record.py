"""`@record`: dataclasses for fxtool's own classes, with their methods compiled ahead of time (fast start).

`dataclasses.dataclass` writes the source of each class's `__init__`, `__repr__`, `__eq__` ... and compiles it
with `exec` when the class is created; with `inspect`, which it imports, that was ~30 ms of every cold start
(the model alone has ~50 classes). `record` takes the same declarations (`@record`, `@record(frozen=True,
slots=True)`, `@record(slots=True, eq=False)`, `field(default=..., default_factory=..., repr=False)`) and
gives a class that behaves as the dataclass would, but takes the methods from `record_methods.py`, which
`tools/gen_records.py` writes from these same declarations (compiled to bytecode once, like any module).

Never stale: each generated entry carries the field spec it was written for; a class whose spec differs (or
that has no entry) is made by `dataclasses` itself and listed in `FALLBACKS` (a test requires it to be empty,
and `tools/gen_records.py --check` fails). `dataclasses.fields`, `replace` and `is_dataclass` work on record
classes too (their `__dataclass_fields__` is built on first use); fxtool itself uses `replace` below.
"""
from __future__ import annotations

__all__ = ["record", "field", "replace", "field_names", "FrozenInstanceError", "FALLBACKS", "SPECS"]

MISSING = type("MISSING", (), {"__repr__": lambda self: "MISSING"})()

SPECS: dict = {}  # "module.QualName" -> the spec the class was declared with (tools/gen_records.py reads it)
FALLBACKS: list = []  # classes made by dataclasses because record_methods.py had no entry for their spec


class FrozenInstanceError(AttributeError):
    """Assigning to a field of a frozen record (dataclasses raises its own class of the same name)."""


class Field:
    """What `field(...)` returns in a class body: a default, a default factory, and whether repr shows it."""
    __slots__ = ("default", "default_factory", "repr")

    def __init__(self, default=MISSING, default_factory=MISSING, repr=True):
        if default is not MISSING and default_factory is not MISSING:
            raise ValueError("cannot specify both default and default_factory")
        self.default, self.default_factory, self.repr = default, default_factory, repr


def field(*, default=MISSING, default_factory=MISSING, repr=True):
    return Field(default, default_factory, repr)


def record(cls=None, /, *, frozen: bool = False, slots: bool = False, eq: bool = True):
    """Make `cls` a dataclass with these options (as `dataclasses.dataclass(frozen=, slots=, eq=)`)."""
    def wrap(c):
        return _make(c, frozen, slots, eq)
    return wrap if cls is None else wrap(cls)


def _own_fields(cls) -> list:
    """[(name, Field)] in declaration order, the fields of record bases first (as dataclasses orders them)."""
    fields = {}
    for base in cls.__mro__[-1:0:-1]:
        for name, f in base.__dict__.get("__record_fields__", {}).items():
            fields[name] = f
    for name in cls.__dict__.get("__annotations__", {}):
        value = cls.__dict__.get(name, MISSING)
        fields[name] = value if isinstance(value, Field) else Field(default=value)
    return list(fields.items())


def spec_of(cls, fields: list, frozen: bool, slots: bool, eq: bool) -> tuple:
    """What the generated methods depend on: the options, whether __init__ ends with __post_init__, and per
    field its name, kind of default and repr flag."""
    kinds = tuple((name, "factory" if f.default_factory is not MISSING else "default" if f.default is not MISSING
                   else "", f.repr) for name, f in fields)
    return (frozen, slots, eq, hasattr(cls, "__post_init__"), kinds)


def _make(cls, frozen: bool, slots: bool, eq: bool):
    fields = _own_fields(cls)
    key = f"{cls.__module__}.{cls.__qualname__}"
    spec = spec_of(cls, fields, frozen, slots, eq)
    SPECS[key] = spec
    from . import record_methods
    entry = record_methods.METHODS.get(key)
    if entry is None or entry[0] != spec:
        return _fallback(cls, fields, frozen, slots, eq)
    names = tuple(name for name, _ in fields)
    own = set(cls.__dict__)
    # a user-defined __hash__ counts as dataclasses counts it (setting __eq__ alone makes __hash__ None)
    explicit_hash = "__hash__" in own and not (cls.__dict__["__hash__"] is None and "__eq__" in own)
    for name, f in fields:  # class attributes that are field declarations go, as dataclasses does
        if name in cls.__dict__:
            if slots or f.default is MISSING:
                delattr(cls, name)
            else:
                setattr(cls, name, f.default)
    if slots:
        cls = _with_slots(cls, names)
    cls.__record_fields__ = dict(fields)
    cls.__match_args__ = names
    cls.__dataclass_fields__ = _DataclassFields(frozen, eq)
    defaults = tuple(f.default for _, f in fields)
    factories = tuple(f.default_factory for _, f in fields)
    methods = entry[1](cls, defaults, factories, MISSING, FrozenInstanceError, _recursive_repr)
    for name in ("__init__", "__repr__", "__eq__"):
        if name in methods and name not in own:
            setattr(cls, name, methods[name])
    if eq and not explicit_hash:
        cls.__hash__ = methods["__hash__"] if frozen else None
    if frozen:
        for name in ("__setattr__", "__delattr__"):
            if name in own:
                raise TypeError(f"cannot overwrite attribute {name} in class {cls.__name__}")
            setattr(cls, name, methods[name])
        if slots:
            cls.__getstate__, cls.__setstate__ = methods["__getstate__"], methods["__setstate__"]
    return cls


def _with_slots(cls, names: tuple):
    """The class made again with __slots__ for its own fields (what dataclasses' slots=True does)."""
    inherited = set()
    for base in cls.__mro__[1:-1]:
        s = base.__dict__.get("__slots__", ())
        inherited.update((s,) if isinstance(s, str) else s)
    d = dict(cls.__dict__)
    d["__slots__"] = tuple(n for n in names if n not in inherited)
    d.pop("__dict__", None)
    d.pop("__weakref__", None)
    qualname = d.get("__qualname__")
    new = type(cls)(cls.__name__, cls.__bases__, d)
    if qualname is not None:
        new.__qualname__ = qualname
    return new


def _recursive_repr(fn):
    """A __repr__ that shows '...' for an object already being shown (as dataclasses' reprlib.recursive_repr)."""
    active = set()

    def wrapper(self):
        key = id(self)
        if key in active:
            return "..."
        active.add(key)
        try:
            return fn(self)
        finally:
            active.discard(key)
    wrapper.__name__, wrapper.__qualname__ = fn.__name__, fn.__qualname__
    return wrapper


def _dataclass_field(f):
    """A record Field as the dataclasses.field with the same default, default_factory and repr."""
    import dataclasses
    return dataclasses.field(default=dataclasses.MISSING if f.default is MISSING else f.default,
                             default_factory=dataclasses.MISSING if f.default_factory is MISSING else f.default_factory,
                             repr=f.repr)


def _fallback(cls, fields: list, frozen: bool, slots: bool, eq: bool):
    """The class made by dataclasses itself (record_methods.py is out of date for it)."""
    import dataclasses
    for name, f in fields:
        if name in cls.__dict__ and isinstance(cls.__dict__[name], Field):
            setattr(cls, name, _dataclass_field(f))
    made = dataclasses.dataclass(frozen=frozen, slots=slots, eq=eq)(cls)
    made.__record_fields__ = dict(fields)
    FALLBACKS.append(f"{made.__module__}.{made.__qualname__}")
    return made


class _DataclassFields:
    """A record class's `__dataclass_fields__`, for the dataclasses API: made on first use by dataclasses from
    the same declarations (a twin class), so only code that calls that API imports dataclasses."""

    def __init__(self, frozen: bool, eq: bool):
        self.frozen, self.eq = frozen, eq

    def __get__(self, obj, owner):
        import dataclasses
        ann = {}
        for base in owner.__mro__[::-1]:
            ann.update(base.__dict__.get("__annotations__", {}))
        ns = {"__annotations__": {}}
        for name, f in owner.__record_fields__.items():
            ns["__annotations__"][name] = ann.get(name, "object")
            ns[name] = _dataclass_field(f)
        twin = dataclasses.dataclass(frozen=self.frozen, eq=self.eq)(type(owner.__name__, (), ns))
        fields = twin.__dataclass_fields__
        type.__setattr__(owner, "__dataclass_fields__", fields)
        return fields


def field_names(obj) -> tuple:
    """The field names of a record (class or instance), in order."""
    return tuple(obj.__record_fields__)


def replace(obj, /, **changes):
    """A copy of the record `obj` with some fields changed (as `dataclasses.replace`)."""
    for name in obj.__record_fields__:
        if name not in changes:
            changes[name] = getattr(obj, name)
    return obj.__class__(**changes)
