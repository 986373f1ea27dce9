r"""The closed loop of a searched immittance: quarter car, motor (and coil), the network as a state space.

Mechanics
---------
The plant is the quarter car of :mod:`formulations.model.quartercar` with one netlist element,
``"a-b:C"``, a capacitor C = b across the motor terminals: the inerter k_t k_e b between body and
stator that the pole at infinity ``b s`` of Y is (b = 0 in the proper branch: the masses keep E
positive definite). Its :meth:`~formulations.model.quartercar.QuarterCar.port_state_space` adds a
force port between body and stator (``B_port``) and the relative velocity (``C_port``), in the same
scaled coordinates as the Table 2 problem, so the RMS values come from the same code, in numpy
and in CasADi (the same ``ops`` backends). The plant is always built with a coil-free vehicle:
the coil is part of the port system below.

Port system
-----------
A state space ``(A_p, B_p, C_p, D_p)`` from ``v_rel = v_s - v_us`` to ``y``, with the motor force
on the body ``F = -k_t k_e y``, so that

    A_cl = [[A_m - kk D_p B_port C_port, -kk B_port C_p], [B_p C_port, A_p]],
    B_cl = [B_m; 0],  C_cl = [C_m - kk D_p D_port C_port, -kk D_port C_p]      (kk = k_t k_e),

where ``D_port`` is the outputs' direct response to the force (the body acceleration's).

* No coil (R_m = L_m = 0, the paper's motor): y = Y v_rel, the admittance form of :mod:`.form`
  scaled by Y0 = baseline damping / kk, b (if any) in the plant.
* Coil: the motor sees ``Y_t = 1/(R_m + s L_m + 1/Y)``. The form then describes the network's
  *impedance* ``Z = 1/Y = (S + C (sI - A)^-1 B + l_inf s)`` scaled by Z0 = 1/Y0 (PR <=> 1/Y PR,
  same McMillan degree, so the search space is the same set of networks).

  - L_m > 0: states (i, x) with ``(L_m + l_inf) i' = v_rel - (R_m + S) i - C x``,
    ``x' = A x + B i``, ``y = i``; the improper branch is ``l_inf = beta^2 >= 0`` (an inductor in
    series, never singular since L_m > 0). Its Y has a zero at infinity.
  - L_m = 0, R_m > 0, proper branch: ``Y_t = (R_m + Z)^-1`` as a proper system with feedthrough
    ``1/(R_m + S)`` (``A - B C/(R_m + S)``, ...). The Y with a pole at infinity (a capacitor across
    the terminals) is the proper impedance with S = 0 and is in this branch.
  - L_m = 0, R_m > 0, improper branch (an impedance pole at infinity: a series inductor, Y with a
    zero at infinity): as for L_m > 0, with the network's series inductance
    ``MIN_SERIES_INDUCTANCE_H + l_inf`` in place of ``L_m + l_inf``. The floor (1e-9 H, the
    paper's smallest inductor) keeps the current state's inductance away from 0, where the state
    equation is singular; a smaller residue at infinity is a limit of the proper branch. Without
    this branch the optimum that uses the coil's own resistance as its damper (R_m in series with
    a series L-C network) is out of reach: at k_t k_e = 1000, R_m = 1 ohm the proper branch of
    degree 3 stopped 1e-4 above the atlas network ``L1 + C1 + (R | L2)``.

The port states are balanced by a constant diagonal similarity (it leaves every RMS unchanged):
without it the couplings ``kk B_port C_p`` and ``B_p C_port`` differ by ~Y0 kk / w0 ~ 90, which
only worsens the conditioning of the Lyapunov system.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from formulations.bound.form import scaled_realisation
from formulations.bound.spec import FREQUENCY_SCALE_RAD_S, BoundSpec
from formulations.model.circuit import NUMPY
from formulations.model.netlist import Netlist
from formulations.model.quartercar import QuarterCar
from formulations.operating_point import OperatingPoint

#: the one-element netlist of the plant: a capacitor (an inerter k_t k_e C) across the terminals
PLANT_NETLIST = "a-b:C"


@lru_cache(maxsize=1)
def plant_model() -> QuarterCar:
    return QuarterCar(Netlist.parse(PLANT_NETLIST))


def admittance_scale(point: OperatingPoint) -> float:
    """Y0 = baseline damping / (k_t k_e) in siemens: the paper's conventional damper as an admittance."""
    return point.baseline_damping_Ns_per_m / point.motor_constant


#: the improper branch behind a purely resistive coil: least series inductance of the network, H
MIN_SERIES_INDUCTANCE_H = 1e-9


def series_inductance_floor_H(spec: BoundSpec, point: OperatingPoint) -> float:
    """The part of the network's series inductance the form does not vary (see the module notes)."""
    R_m, L_m = point.coil
    return MIN_SERIES_INDUCTANCE_H if spec.improper and L_m == 0 and R_m > 0 else 0.0


def _matrix(rows, n_rows: int, n_cols: int, ops):
    """A backend matrix from nested lists of scalars (floats or SX)."""
    if ops is NUMPY:
        return np.array(rows, dtype=float).reshape(n_rows, n_cols)
    import casadi as ca

    if n_rows == 0 or n_cols == 0:
        return ca.SX(n_rows, n_cols)
    return ca.vertcat(*[ca.horzcat(*[ca.SX(e) for e in row]) for row in rows])


def port_system(spec: BoundSpec, theta, point: OperatingPoint, ops=NUMPY, balance: bool = True):
    """``(A_p, B_p, C_p, D_p, b)``: the port system from v_rel to y (F = -kk y) and the inerter's C.

    ``b`` is the capacitance (F) of the plant's capacitor: the admittance's b without a coil,
    0 with one. ``balance=False`` gives the unbalanced SI realisation.
    """
    A_h, B_h, C_h, D_h, b_h = scaled_realisation(spec, theta)
    n = spec.n_states
    w0, Y0, kk = FREQUENCY_SCALE_RAD_S, admittance_scale(point), point.motor_constant
    R_m, L_m = point.coil
    if not point.vehicle.has_coil:
        sigma = math.sqrt(kk * Y0 / w0) if balance else 1.0
        A = [[w0 * a for a in row] for row in A_h]
        B = [[w0 * sigma * e] for e in B_h]
        C = [[Y0 / sigma * e for e in C_h]]
        return (_matrix(A, n, n, ops), _matrix(B, n, 1, ops), _matrix(C, 1, n, ops), Y0 * D_h, Y0 * b_h / w0)
    Z0 = 1.0 / Y0
    d = R_m + Z0 * D_h
    L_fixed = L_m + series_inductance_floor_H(spec, point)
    if L_fixed > 0:
        Lt = L_fixed + Z0 * b_h / w0
        # i scaled by sigma, x by sigma * tau (a diagonal similarity, from the nominal inductance)
        sigma = math.sqrt(kk * L_fixed) if balance else 1.0
        tau = math.sqrt(Z0 / (w0 * L_fixed)) if balance else 1.0
        A = [[-d / Lt] + [-Z0 * C_h[k] / Lt * tau for k in range(n)]]
        A += [[w0 * B_h[i] / tau] + [w0 * A_h[i][k] for k in range(n)] for i in range(n)]
        B = [[sigma / Lt]] + [[0.0] for _ in range(n)]
        C = [[1.0 / sigma] + [0.0] * n]
        return (_matrix(A, n + 1, n + 1, ops), _matrix(B, n + 1, 1, ops), _matrix(C, 1, n + 1, ops), 0.0, 0.0)
    sigma = math.sqrt(kk / (w0 * (R_m + Z0))) if balance else 1.0
    A = [[w0 * A_h[i][k] - w0 * B_h[i] * Z0 * C_h[k] / d for k in range(n)] for i in range(n)]
    B = [[w0 * sigma * B_h[i] / d] for i in range(n)]
    C = [[-Z0 * C_h[k] / d / sigma for k in range(n)]]
    return (_matrix(A, n, n, ops), _matrix(B, n, 1, ops), _matrix(C, 1, n, ops), 1.0 / d, 0.0)


def closed_loop(spec: BoundSpec, theta, point: OperatingPoint, ops=NUMPY):
    """``(A, B, C)`` from the road white noise to (BA, SWS, DTL) with the searched network in the loop."""
    A_p, B_p, C_p, D_p, b = port_system(spec, theta, point, ops)
    vehicle = point.vehicle.with_coil(0.0, 0.0)
    road = point.road
    A_m, B_m, C_m, B_q, C_q, D_q = plant_model().port_state_space(vehicle, {"C": b}, road.decay_per_s,
                                                                  road.gain, ops)
    kk = point.motor_constant
    top_left = A_m - kk * D_p * ops.mm(B_q, C_q)
    left = C_m - kk * D_p * ops.mm(D_q, C_q)
    n_p = A_p.shape[0]
    if n_p == 0:
        return top_left, B_m, left
    A = ops.vcat([ops.hcat([top_left, -kk * ops.mm(B_q, C_p)]), ops.hcat([ops.mm(B_p, C_q), A_p])])
    B = ops.vcat([B_m, ops.zeros(n_p, 1)])
    C = ops.hcat([left, -kk * ops.mm(D_q, C_p)])
    return A, B, C


__all__ = ["MIN_SERIES_INDUCTANCE_H", "PLANT_NETLIST", "admittance_scale",
           "series_inductance_floor_H", "closed_loop", "plant_model", "port_system"]
