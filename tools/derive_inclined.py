"""Derive the 5-degree-of-freedom inclined-orbit tether equations with sympy and generate
``webmbs/analytic/_inclined_generated.py``.

The model (McKenzie 2010, ch. 4) is a rigid line of point masses, its centre of mass (CoM)
at

    r_c = R (cos theta, sin theta cos iota, sin theta sin iota)          (ECI)

and point ``i`` at ``r_i = r_c + s_i u`` with ``Σ m_i s_i = 0``. The tether direction ``u``
is given by two angles (psi, alpha) in one of four ways:

- ``local``: relative to the CoM's orbital (LVLH) frame, ``u = C(theta, iota) u_L`` with
  ``C = Rx(iota) Rz(theta)`` (columns: radial, along-track, orbit normal) and
  ``u_L = (cos a cos p, cos a sin p, sin a)`` (ZY) or ``(cos a cos p, sin p, sin a cos p)``
  (YZ);
- ``global``: the same two formulas read directly as ECI components.

Two derivations live here:

1. :func:`derive_reduced` (the one the generated module is printed from): the kinetic
   energy ``T = 1/2 M |dr_c/dt|^2 + 1/2 I |du/dt|^2`` with the total mass ``M`` and the
   inertia ``I = Σ m_i s_i^2`` as symbols. Lagrange's equations ``d/dt(dT/dqdot) - dT/dq
   = Q`` are expanded by the chain rule into ``mass_matrix @ qddot = forcing + Q`` (the
   mass matrix is the Hessian of T in the rates; ``forcing = dT/dq - (d2T/dqdot dq) qdot``
   collects the velocity terms). Gravity and torques are not part of the printed code:
   ``webmbs/analytic/inclined.py`` adds ``-dV/dq`` of the exact point-mass potential (a
   function of R and ``c = r_c . u / R`` only) and the torque's generalised forces, using
   the printed ``u`` and ``du/dq``.
2. :func:`derive_particles` (the independent check the tests call): the kinetic energy
   summed over ``n`` particles, ``Σ 1/2 m_i |dr_i/dt|^2`` (no use of ``Σ m_i s_i = 0``),
   gravity ``-Σ mu m_i / |r_i|`` from the Cartesian components, and a torque vector
   ``tau`` (ECI) through its virtual work, ``Q_j = tau . (u × du/dq_j)``.

Run ``python tools/derive_inclined.py`` to regenerate the module (and ``--check`` to only
report whether the file on disk is current). sympy is a test-only dependency; nothing under
``webmbs/`` imports this file.
"""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

FORMS = ("local", "global")
SEQUENCES = ("ZY", "YZ")
COORDINATES = ("R", "theta", "iota", "psi", "alpha")
RATES = ("Rdot", "thetadot", "iotadot", "psidot", "alphadot")
GENERATED = Path(__file__).resolve().parents[1] / "webmbs" / "analytic" / "_inclined_generated.py"


def _symbols():
    q = sp.symbols(" ".join(COORDINATES), real=True)
    qd = sp.symbols(" ".join(RATES), real=True)
    return sp.Matrix(q), sp.Matrix(qd)


def _rot_x(angle):
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_z(angle):
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _angle_vector(p, a, sequence: str):
    cp, sp_, ca, sa = sp.cos(p), sp.sin(p), sp.cos(a), sp.sin(a)
    if sequence == "ZY":
        return sp.Matrix([ca * cp, ca * sp_, sa])
    if sequence == "YZ":
        return sp.Matrix([ca * cp, sp_, sa * cp])
    raise ValueError(f"'sequence' must be one of {list(SEQUENCES)} (got {sequence!r})")


def kinematics(form: str, sequence: str):
    """``(q, qd, r_c, u)``: symbols and the ECI CoM position and tether unit vector."""
    if form not in FORMS:
        raise ValueError(f"'form' must be one of {list(FORMS)} (got {form!r})")
    q, qd = _symbols()
    R, theta, iota, psi, alpha = q
    frame = _rot_x(iota) * _rot_z(theta)  # LVLH -> ECI
    r_c = R * frame[:, 0]
    u_angles = _angle_vector(psi, alpha, sequence)
    u = frame * u_angles if form == "local" else u_angles
    return q, qd, r_c, u


def _lagrange(kinetic, q, qd):
    """Mass matrix (Hessian of T in the rates) and velocity forcing of Lagrange's equations."""
    dT_dqd = sp.Matrix([kinetic]).jacobian(qd).T
    mass_matrix = dT_dqd.jacobian(qd)
    forcing = sp.Matrix([kinetic]).jacobian(q).T - dT_dqd.jacobian(q) * qd
    return mass_matrix, forcing


@functools.lru_cache(maxsize=8)
def derive_reduced(form: str, sequence: str) -> dict[str, object]:
    """Symbolic terms printed into the generated module, for one form and sequence.

    ``{"mass_matrix", "forcing", "u", "du_dq", "kinetic", "q", "qd", "M", "I"}``. The
    rotational kinetic energy is simplified through ``|du/dt| = |C^T du/dt|`` (local form)
    and ``trigsimp`` so the printed code stays small.
    """
    q, qd, r_c, u = kinematics(form, sequence)
    M, inertia = sp.symbols("M I", positive=True)
    theta, iota = q[1], q[2]
    v_c = r_c.jacobian(q) * qd
    # |dr_c/dt|^2 = Rdot^2 + R^2 thetadot^2 + R^2 sin^2(theta) iotadot^2
    v_c2 = sp.trigsimp(sp.expand(v_c.dot(v_c)))
    du = u.jacobian(q) * qd
    if form == "local":
        frame = _rot_x(iota) * _rot_z(theta)
        du_local = (frame.T * du).applyfunc(lambda e: sp.trigsimp(sp.expand(e)))
        du2 = du_local.dot(du_local)
    else:
        du2 = sp.trigsimp(sp.expand(du.dot(du)))
    kinetic = M * v_c2 / 2 + inertia * du2 / 2
    mass_matrix, forcing = _lagrange(kinetic, q, qd)
    return {
        "mass_matrix": mass_matrix,
        "forcing": forcing,
        "u": u,
        "du_dq": u.jacobian(q),
        "kinetic": kinetic,
        "q": q,
        "qd": qd,
        "M": M,
        "I": inertia,
    }


@functools.lru_cache(maxsize=16)
def derive_particles(form: str, sequence: str, n_points: int) -> dict[str, object]:
    """Lagrange's equations of ``n_points`` particles, from first principles.

    ``{"mass_matrix", "forcing", "args"}`` with ``mass_matrix @ qddot = forcing`` and
    ``args = (m_0.., s_0.., mu, tau_x, tau_y, tau_z, q.., qd..)``. ``forcing`` includes
    gravity ``-dV/dq`` and the generalised forces of the ECI torque vector ``tau``.
    """
    q, qd, r_c, u = kinematics(form, sequence)
    mu = sp.symbols("mu", positive=True)
    tau = sp.Matrix(sp.symbols("tau_x tau_y tau_z", real=True))
    masses = sp.symbols(f"m0:{n_points}", positive=True)
    offsets = sp.symbols(f"s0:{n_points}", real=True)
    kinetic = sp.Integer(0)
    potential = sp.Integer(0)
    for m_i, s_i in zip(masses, offsets, strict=True):
        r_i = r_c + s_i * u
        v_i = r_i.jacobian(q) * qd
        kinetic += m_i * v_i.dot(v_i) / 2
        potential += -mu * m_i / sp.sqrt(r_i.dot(r_i))
    mass_matrix, forcing = _lagrange(kinetic, q, qd)
    du_dq = u.jacobian(q)
    # Virtual work of a torque on the line: tau . (u × δu) = Σ_j tau . (u × du/dq_j) δq_j.
    generalised = sp.Matrix([tau.dot(u.cross(du_dq[:, j])) for j in range(5)])
    forcing = forcing - sp.Matrix([potential]).jacobian(q).T + generalised
    args = (*masses, *offsets, mu, *tau, *q, *qd)
    return {"mass_matrix": mass_matrix, "forcing": forcing, "args": args}


@functools.lru_cache(maxsize=16)
def particle_accelerations_function(
    form: str, sequence: str, n_points: int
) -> Callable[..., np.ndarray]:
    """Numeric ``f(masses, offsets, mu, tau_vec, y) -> qddot`` (shape (5,)) of
    :func:`derive_particles`; ``y`` is the 10-state ``(q, qdot)`` in SI units."""
    d = derive_particles(form, sequence, n_points)
    mass_fn = sp.lambdify(d["args"], d["mass_matrix"], "numpy", cse=True)
    forcing_fn = sp.lambdify(d["args"], d["forcing"], "numpy", cse=True)

    def accelerations(masses, offsets, mu, tau_vec, y) -> np.ndarray:
        values = (*masses, *offsets, mu, *tau_vec, *y)
        mass = np.asarray(mass_fn(*values), dtype=float)
        force = np.asarray(forcing_fn(*values), dtype=float).reshape(5)
        return np.linalg.solve(mass, force)

    return accelerations


# Code generation -----------------------------------------------------------------------------
_HEADER = '''"""GENERATED by tools/derive_inclined.py -- do not edit; rerun the script instead.

Kinetic terms of Lagrange's equations of the 5-degree-of-freedom rigid tether on an inclined
orbit (see :mod:`webmbs.analytic.inclined`), for the local and global angle forms and the ZY
and YZ sequences. Each ``<form>_<sequence>_terms(q, qd, M, I)`` returns
``(mass_matrix, forcing)`` as nested lists with ``mass_matrix @ qddot = forcing + Q`` (gravity
and torques enter through ``Q``); each ``<form>_<sequence>_direction(q)`` returns the ECI
tether unit vector ``u`` and its Jacobian ``du/dq`` (3 x 5). ``q = (R, theta, iota, psi,
alpha)`` [m, rad, rad, rad, rad], ``qd`` their rates, ``M`` [kg], ``I`` [kg m^2]. Scalar
(float) arguments only.
"""

# ruff: noqa
# fmt: off
from math import cos, sin
'''


#: Longest generated function [lines]; a longer one is printed as a chain of stages (see
#: :func:`_print_function`).
MAX_LINES = 50


def _print_rows(printer, entries: list, rows: int, cols: int) -> str:
    """A Python list literal: a flat list of a column, else a list of rows."""
    text = [printer.doprint(e) for e in entries]
    if cols == 1:
        return "[" + ", ".join(text) + "]"
    row_text = ["[" + ", ".join(text[r * cols : (r + 1) * cols]) + "]" for r in range(rows)]
    return "[\n        " + ",\n        ".join(row_text) + ",\n    ]"


def _print_body(name, params, unpack, temporaries, returned: str) -> str:
    """``def name(params):`` unpacking, the temporaries and ``return <returned>``."""
    printer = PythonCodePrinter({"fully_qualified_modules": False})
    lines = [f"def {name}({', '.join(params)}):"]
    lines += [f"    {line}" for line in unpack]
    lines += [f"    {sym} = {printer.doprint(expr)}" for sym, expr in temporaries]
    lines.append(f"    return {returned}")
    return "\n".join(lines) + "\n"


def _stages(replacements: list, first: int, last: int) -> list[list]:
    """``replacements`` cut into consecutive stages: the last holds at most ``last``, the
    others at most ``first`` and about equally many."""
    n_last = min(len(replacements), last)
    rest = len(replacements) - n_last
    k = -(-rest // first)
    bounds = [round(i * rest / k) for i in range(k + 1)] if k else [0]
    stages = [replacements[bounds[i] : bounds[i + 1]] for i in range(k)]
    return [*stages, replacements[rest:]]


def _print_staged(name, params, unpack, replacements, outputs, returned: str) -> str:
    """``name`` as a chain of helpers ``_<name>_<k>``, each computing a run of the ``cse``
    temporaries and handing on those still needed (same expressions, same values)."""
    tail = returned.count("\n") + 1
    stages = _stages(replacements, MAX_LINES - len(unpack) - 3, MAX_LINES - len(unpack) - 1 - tail)
    in_outputs = set().union(*(sp.sympify(e).free_symbols for e in outputs))
    carried, defined = [], []
    for i, stage in enumerate(stages):
        defined += [sym for sym, _expr in stage]
        used = set().union(in_outputs, *(e.free_symbols for st in stages[i + 1 :] for _s, e in st))
        carried.append([sym for sym in defined if sym in used])
    blocks, calls = [], []
    for i, stage in enumerate(stages):
        helper = f"_{name}_{i}"
        inputs = [*params, *(str(s) for s in carried[i - 1])] if i else list(params)
        out = returned if i == len(stages) - 1 else "(" + ", ".join(map(str, carried[i])) + ",)"
        blocks.append(_print_body(helper, inputs, unpack, stage, out))
        arguments = ", ".join(params) + (", *t" if i else "")
        calls.append(f"{'return' if i == len(stages) - 1 else 't ='} {helper}({arguments})")
    main = f"def {name}({', '.join(params)}):\n" + "".join(f"    {c}\n" for c in calls)
    return "\n\n".join([*blocks, main])


def _print_function(name: str, params: list[str], unpack: list[str], outputs: list) -> str:
    """Python source of one function returning ``outputs`` (Matrices/lists) after ``cse``.

    One longer than :data:`MAX_LINES` is printed by :func:`_print_staged` instead.
    """
    flat = []
    shapes = []
    for out in outputs:
        mat = sp.Matrix(out)
        shapes.append(mat.shape)
        flat.extend(list(mat))
    replacements, reduced = sp.cse(flat, symbols=sp.numbered_symbols("x"), optimizations="basic")
    printer = PythonCodePrinter({"fully_qualified_modules": False})
    pieces = []
    pos = 0
    for rows, cols in shapes:
        pieces.append(_print_rows(printer, reduced[pos : pos + rows * cols], rows, cols))
        pos += rows * cols
    returned = "(\n    " + ",\n    ".join(pieces) + ",\n    )"
    whole = _print_body(name, params, unpack, replacements, returned)
    if whole.count("\n") <= MAX_LINES:
        return whole
    return _print_staged(name, params, unpack, replacements, reduced, returned)


def generate_source() -> str:
    """The text of ``webmbs/analytic/_inclined_generated.py``."""
    blocks = [_HEADER]
    unpack_q = ["R, theta, iota, psi, alpha = q"]
    unpack_qd = ["Rdot, thetadot, iotadot, psidot, alphadot = qd"]
    for form in FORMS:
        for sequence in SEQUENCES:
            d = derive_reduced(form, sequence)
            blocks.append(
                _print_function(
                    f"{form}_{sequence}_terms",
                    ["q", "qd", "M", "I"],
                    unpack_q + unpack_qd,
                    [d["mass_matrix"], d["forcing"]],
                )
            )
            blocks.append(
                _print_function(
                    f"{form}_{sequence}_direction", ["q"], unpack_q, [d["u"], d["du_dq"]]
                )
            )
    names = [f"{f}_{s}_{k}" for f in FORMS for s in SEQUENCES for k in ("terms", "direction")]
    table = "FUNCTIONS = {\n" + "".join(
        f'    ("{f}", "{s}"): ({f}_{s}_terms, {f}_{s}_direction),\n'
        for f in FORMS
        for s in SEQUENCES
    )
    blocks.append(table + "}\n")
    blocks.append("__all__ = [" + ", ".join(f'"{n}"' for n in [*names, "FUNCTIONS"]) + "]\n")
    return "\n\n".join(blocks)


def main(argv: list[str] | None = None) -> int:
    """Write (or with ``--check`` compare) the generated module."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only compare with the file")
    args = parser.parse_args(argv)
    source = generate_source()
    if args.check:
        current = GENERATED.read_text() if GENERATED.exists() else ""
        same = current == source
        print(f"{GENERATED}: {'up to date' if same else 'OUT OF DATE'}")
        return 0 if same else 1
    GENERATED.write_text(source)
    print(f"wrote {GENERATED} ({source.count(chr(10))} lines)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
