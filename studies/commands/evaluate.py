"""``hmdv evaluate``: RMS responses of one suspension at one operating point."""
from __future__ import annotations

from formulations.defaults import DEFAULT_BASELINE_DAMPING_NS_PER_M
from formulations.h2.lyapunov import NotStable, evaluate
from formulations.model.quartercar import QuarterCar
from studies.options import UsageError, emit
from studies.options import add_road_args, add_suspension_args, parse_values, positive_float, road_from


def register(sub):
    p = sub.add_parser("evaluate", help="RMS body acceleration, working space and tyre load of one suspension",
                       description="Evaluate the RMS of BA (m/s^2), SWS (m) and DTL (N) analytically (H2 norm). "
                                   "All values in SI.")
    add_suspension_args(p)
    p.add_argument("--values", metavar="L1=..,L2=..,C1=..,C2=..,R=..",
                   help="element values in SI (H, F, ohm); presets default to the paper's Table 2 values")
    p.add_argument("--damping", type=positive_float, metavar="C", help="damper of --passive in N s/m")
    add_road_args(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def suspension_from(args):
    """(label, QuarterCar, default values) for --network / --netlist / --passive."""
    if getattr(args, "passive", False):
        return "Z0", QuarterCar(None), {}
    from formulations.paper.presets import resolve

    if args.network:
        from formulations.paper.data import TABLE2_SI

        return args.network, QuarterCar(resolve(args.network)), dict(TABLE2_SI.get(args.network, {}))
    return args.netlist, QuarterCar(resolve(args.netlist)), {}


def run(args):
    label, model, defaults = suspension_from(args)
    if model.network is None:
        if args.values:
            raise UsageError("--passive takes --damping, not --values")
        c = args.damping or args.baseline_damping or DEFAULT_BASELINE_DAMPING_NS_PER_M
        values = {"c": c}
    else:
        if args.damping:
            raise UsageError("--damping applies to --passive only")
        values = {**defaults, **parse_values(args.values)} if args.values else defaults
        values = model.network.check_values(values)
    road = road_from(args)
    try:
        rms = evaluate(model, values, road).as_dict()
        stable = True
    except NotStable:
        rms, stable = None, False
    payload = {"network": label, "values": values, "speed_m_s": road.speed_m_s,
               "noise_intensity": road.noise_intensity, "stable": stable, "rms": rms}
    emit(args, payload, _text(payload))
    return 0


def _text(p) -> str:
    vals = ", ".join(f"{k}={v:.6g}" for k, v in p["values"].items())
    head = f"{p['network']}  [{vals}]  u={p['speed_m_s']:g} m/s  q={p['noise_intensity']:g}"
    if not p["stable"]:
        return head + "\nnot stable: the closed loop has no finite RMS"
    r = p["rms"]
    return head + f"\nRMS BA  = {r['BA']:.6g} m/s^2\nRMS SWS = {r['SWS']:.6g} m\nRMS DTL = {r['DTL']:.6g} N"
