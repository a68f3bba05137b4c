"""The catalogue of bad inputs and faults that ``tools/edge_audit.py`` measures.

Each :class:`Case` is a snippet of Python that the audit runs in a child process with the
names of :mod:`edge_cases.helpers` in scope (``wm``, the small reference models, ``cli``,
``check``, ...). The case says what a good library does with it:

- ``expect``: the word (or any of several words) a clean error must name: the argument, the
  knob to change or the path;
- ``allow``: besides a clean error, ``"warning"`` (the run may complete with a webmbs
  warning) and ``"accepted"`` (a valid input that may be built or run without a word);
- the snippet itself calls ``check(...)`` for what a completed run must satisfy (a failed
  check is a silently wrong result).
"""

from __future__ import annotations

from dataclasses import dataclass, field

CATEGORIES = ("constructors", "runtime", "files", "cli", "studies")

#: default wall timeout [s] of one case, by category
TIMEOUTS = {"constructors": 20.0, "runtime": 60.0, "files": 40.0, "cli": 60.0, "studies": 90.0}


@dataclass(frozen=True)
class Case:
    """One bad input or fault.

    Args:
        id: unique name, ``category/family/what``.
        category: one of :data:`CATEGORIES`.
        code: the Python the child runs.
        expect: the word(s) a clean error message must contain (any of them, any case).
        allow: outcomes besides a clean error that are fine: ``"warning"``, ``"accepted"``.
        family: cases of one family run one after another in the same child process.
        timeout: wall timeout [s]; None: the category's default.
        note: where the case comes from (the issue's words) or what it probes.
    """

    id: str
    category: str
    code: str
    expect: tuple[str, ...]
    allow: frozenset[str] = field(default_factory=frozenset)
    family: str = ""
    timeout: float | None = None
    note: str = ""

    def wall_timeout(self, override: float | None = None) -> float:
        """The case's timeout [s]: ``override``, else its own, else its category's."""
        if override is not None:
            return override
        return self.timeout if self.timeout is not None else TIMEOUTS[self.category]


def case(
    id: str,
    code: str,
    expect: str | tuple[str, ...],
    *,
    allow: tuple[str, ...] = (),
    family: str = "",
    timeout: float | None = None,
    note: str = "",
) -> Case:
    """A :class:`Case`; the category is the first part of ``id``."""
    words = (expect,) if isinstance(expect, str) else tuple(expect)
    category = id.split("/", 1)[0]
    return Case(id, category, code, words, frozenset(allow), family or id, timeout, note)


def catalogue() -> list[Case]:
    """Every case, in category order; ids are unique."""
    from edge_cases import cli_cases, constructors, files, runtime, studies

    cases = [
        *constructors.cases(),
        *runtime.cases(),
        *files.cases(),
        *cli_cases.cases(),
        *studies.cases(),
    ]
    seen: set[str] = set()
    for c in cases:
        if c.id in seen:
            raise ValueError(f"duplicate case id {c.id!r}")
        if c.category not in CATEGORIES:
            raise ValueError(f"case {c.id!r} has no known category")
        seen.add(c.id)
    return cases
