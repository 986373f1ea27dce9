"""The H2 RMS against a seeded Monte-Carlo simulation of the same model."""

from formulations.h2.lyapunov import evaluate
from formulations.model.netlist import Netlist
from formulations.model.quartercar import QuarterCar
from formulations.operating_point import OperatingPoint
from formulations.analysis.simulate import simulate


def _agree(model, params, point, seed):
    sim = simulate(model, params, point, duration_s=400.0, dt_s=2e-3, seed=seed)
    h2 = evaluate(model, params, point.road, point.vehicle).to_dict()
    mc, se = sim.rms(), sim.rms_standard_error()
    for k in h2:
        # 4 standard errors: fails on a wrong model, passes on noise
        assert abs(mc[k] - h2[k]) < 4 * se[k], (k, mc[k], h2[k], se[k])
        assert se[k] < 0.05 * h2[k]


def test_passive_simulation_matches_h2():
    _agree(QuarterCar(None), {"c": 1500.0}, OperatingPoint.at(speed_m_s=20.0), seed=1)


def test_well_damped_network_simulation_matches_h2():
    # R across the terminals is a 1500 N s/m damper; the L-C branch adds a spring-inerter path
    net = Netlist.parse("a-b:R a-c:L1 c-d:C1 d-b:R2")
    params = {"R": 6.5e-4, "L1": 5e-4, "C1": 0.3, "R2": 2e-3}
    _agree(QuarterCar(net), params, OperatingPoint.at(speed_m_s=10.0), seed=2)


def test_simulation_detects_a_wrong_variance():
    """The statistical check must be able to fail: a 10% error is far outside 4 standard errors."""
    model, params, point = QuarterCar(None), {"c": 1500.0}, OperatingPoint.at()
    sim = simulate(model, params, point, duration_s=400.0, dt_s=2e-3, seed=3)
    h2 = evaluate(model, params, point.road, point.vehicle).to_dict()
    se = sim.rms_standard_error()
    assert all(abs(sim.rms()[k] - 1.1 * h2[k]) > 4 * se[k] for k in h2)
