"""H2 RMS against the exact rational reference, over the whole search box."""
import itertools

import numpy as np
import pytest

from formulations.h2.exact import exact_rms
from formulations.h2.lyapunov import NotStable, evaluate
from formulations.paper.presets import PRESETS, resolve
from formulations.paper.data import TABLE2_SI
from formulations.model.quartercar import QuarterCar
from formulations.model.road import Road

UPPER = {"L": 0.8, "C": 0.8, "R": 1000.0}
LOWER = 1e-9
ROAD = Road(noise_intensity=0.5)
#: The issue's exception: an all-but-undamped loop may be 1e-3 off or called not stable.
#: The issue recognises it by RMS BA > 1e4 m/s^2. Corners that lock the suspension (body,
#: stator and rotor move as one on the tyre) are as undamped, with exact closed-loop damping
#: ratios of 3e-6 and less (decay times of hours), but their BA stays near 950 m/s^2 (100 g);
#: the exact poles recognise them instead.
UNDAMPED_BA = 1e4
UNDAMPED_ZETA = 1e-5


def all_but_undamped(net, values, exact) -> bool:
    if exact["BA"] > UNDAMPED_BA:
        return True
    # the exact poles only where they decide (their root finding is most of the reference's time)
    return exact_rms(net, values, q=0.5, with_damping=True)["min_damping_ratio"] < UNDAMPED_ZETA


def corners(net):
    for bits in itertools.product((0, 1), repeat=len(net.names)):
        yield {n: (UPPER[n[0]] if b else LOWER) for n, b in zip(net.names, bits)}


def random_points(net, n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield {k: 10 ** rng.uniform(np.log10(LOWER), np.log10(UPPER[k[0]])) for k in net.names}


def check(net, values):
    """The relative error at ``values`` (0 for an all-but-undamped loop, which may be 1e-3 off)."""
    exact = exact_rms(net, values, q=0.5)
    try:
        ours = evaluate(QuarterCar(net), values, ROAD).to_dict()
    except NotStable:
        ours = None
    if exact is None:
        assert ours is None, f"exact reference: not stable; ours: {ours}"
        return 0.0
    if ours is None:
        assert all_but_undamped(net, values, exact), f"ours: not stable; exact {exact} at {values}"
        return 0.0
    err = max(abs(ours[k] - exact[k]) / exact[k] for k in ours)
    if err <= 1e-6:
        return err
    assert all_but_undamped(net, values, exact) and err <= 1e-3, \
        f"relative error {err:.3g} at {values}: exact {exact}, ours {ours}"
    return 0.0


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PRESETS))
def test_presets_at_corners_random_points_and_paper_values(name):
    net = resolve(name)
    points = [*corners(net), *random_points(net, 6, seed=int(name[1:])), TABLE2_SI[name]]
    worst = max(check(net, v) for v in points)
    assert worst <= 1e-6


def test_passive_damper_matches_exact():
    for c in (50.0, 860.6, 5000.0):
        exact = exact_rms(None, None, damping=c, q=0.5)
        ours = evaluate(QuarterCar(None), {"c": c}, ROAD).to_dict()
        for k in ours:
            assert ours[k] == pytest.approx(exact[k], rel=1e-9)


@pytest.mark.parametrize("text", [
    "a-b:C1 a-c:R c-b:L1",          # capacitor straight across the terminals: improper admittance
    "a-c:L1 c-b:L2 a-b:R",          # inductive path a-b: pole at s=0, an inductor loop with k_s
    "a-c:C1 c-b:C2 a-b:R",          # capacitor-only cut-set at c: conserved charge
    "a-c:R c-d:L1 d-b:C1 a-d:C2",
])
def test_structural_special_cases(text):
    net = resolve(text)
    values = {n: {"R": 1e-3, "L": 1e-3, "C": 0.3}[n[0]] for n in net.names}
    assert check(net, values) <= 1e-6


def test_lossless_loop_is_not_stable():
    net = resolve("a-c:L1 c-b:C1")
    with pytest.raises(NotStable):
        evaluate(QuarterCar(net), {"L1": 1e-3, "C1": 0.1}, ROAD)
    assert exact_rms(net, {"L1": 1e-3, "C1": 0.1}, q=0.5) is None


def test_two_conserved_charges_through_tiny_capacitors():
    """Two capacitor cut-sets whose deflation directions agree to 1e-9 (found by the atlas): the
    Gram matrix of the old projector was singular in double precision; the RMS is still exact."""
    net = resolve("a-c:C1 c-b:R c-d:C2 d-e:C3 e-b:C4")
    values = dict(C1=0.7557632415317644, R=0.09371803917098744, C2=1.0005290473032547e-09,
                  C3=1.0009597928517475e-09, C4=0.7961939641940131)
    assert check(net, values) <= 1e-6


@pytest.mark.parametrize("r2_ohm, rtol", [(1e-9, 1e-8), (1e-10, 1e-6), (8.6e-12, 1e-3)])
def test_a_tiny_resistor_beside_a_capacitor(r2_ohm, rtol):
    """(R1 | C1) + (R2 | C2), R2 C2 down to 6e-16 s (Atlas II's multi-resistor optima): the outputs hold
    ~1/R2 times a difference of states. With the Gramian stored in the original coordinates the RMS was
    1.7e-5 off at R2 = 1e-9 ohm, 3e-4 at 1e-10 and 24 % at 8.6e-12 (the wide box); in Schur coordinates it
    is 1e-9, 4e-7 and 1e-4 off."""
    net = resolve("a-c:R1 a-c:C1 c-b:R2 c-b:C2")
    values = {"R1": 3.8e-4, "C1": 0.8, "R2": r2_ohm, "C2": 6.7e-5}
    exact = exact_rms(net, values, q=0.5)
    ours = evaluate(QuarterCar(net), values, ROAD).to_dict()
    assert max(abs(ours[k] / exact[k] - 1) for k in ours) <= rtol
