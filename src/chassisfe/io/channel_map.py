"""The channel map (docs/testdata.md): what each logged channel is in the model, the test the
log records and the processing settings, one YAML file read into a
:class:`~chassisfe.model.testlog.ChannelMap` (errors name file, line and field).

::

    test: {kind: bump, height_mm: 25.4, length_mm: 101.6, after_s: 0.3}
    processing: {rate_hz: 500, cutoff_hz: 40, order: 4, max_lag_s: 5}
    channels:
      Damper Pos FL: {quantity: spring_dl, corner: LF, sign: -1}
      Ground Speed:  {quantity: speed}
      Wheel Speed FL: {quantity: wheel_speed, corner: LF}
      Steer Rack:    {quantity: rack_travel}
      Acc Z:         {quantity: acceleration, axis: z, node: FB1}
      Gyro X:        {quantity: angular_rate, axis: x}
      SG front:      {quantity: strain, member: [FB1, FLCAF1], position: 0.5,
                      angle_deg: 90, direction: axial, gauge_factor: 2.11,
                      tolerance: {nrmse: 0.05, r2: 0.95}}
    tolerance: {nrmse: 0.10}      # every channel's pass/fail, unless its own says otherwise

A channel of the log that the map does not name is not read (the correlation notes it); a
mapped channel's unit (the file's, or ``units:``) must be of its quantity's kind.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..model.testlog import (DIRECTIONS, DYNAMIC, QUANTITIES, TEST_KINDS, ChannelMap,
                             ChannelSpec, TestSpec)
from .logger_csv import convert
from .yaml_doc import YamlDoc, mapping, number, read_input, text

CHANNEL_FIELDS = ("quantity", "corner", "axis", "node", "position", "position_mm", "member",
                  "angle_deg", "facing", "direction", "gauge_factor", "logger_gauge_factor", "sign",
                  "scale", "offset", "units", "fit", "weight", "tolerance")
#: pass/fail limits of a channel: nrmse and rms (the channel's display units: ue, mm, deg/s,
#: g, N, m/s) at most, r2 at least (where the signal varies), peak_percent: the same-sign
#: peak's error at most this % of the measured peak
TOLERANCES = ("nrmse", "r2", "rms", "peak_percent")
NEEDS = {"spring_dl": ("corner",), "wheel_speed": ("corner",), "acceleration": ("axis",),
         "angular_rate": ("axis",), "strain": ("member", "position", "gauge_factor")}


def load_channel_map(path: str | Path) -> ChannelMap:
    path = Path(path)
    if not path.is_file():
        raise InputError("channel map not found", file=str(path))
    doc = YamlDoc(read_input(path, "channel map"), str(path))
    top = mapping(doc, doc.data, (), ("test", "processing", "channels", "tolerance"),
                  ("channels",))
    default_tol = _tolerance(doc, top.get("tolerance"), ("tolerance",))
    t = mapping(doc, top.get("test") or {}, ("test",),
                ("kind", "height_mm", "length_mm", "corners", "after_s", "support", "tyre"))
    kind = t.get("kind", "bump")
    if kind not in TEST_KINDS:
        raise doc.error(("test", "kind"), f"must be one of {', '.join(TEST_KINDS)}, "
                        f"got {kind!r}")
    corners = t.get("corners")
    if corners is not None and (not isinstance(corners, list) or not corners):
        raise doc.error(("test", "corners"), "must be a list of corner names")
    support = t.get("support", "spider")
    if support not in ("spider", "connectors"):
        raise doc.error(("test", "support"), f"must be spider or connectors, got {support!r}")
    test = TestSpec(kind,
                    number(doc, t.get("height_mm", 25.4), ("test", "height_mm")) * 1e-3,
                    number(doc, t.get("length_mm", 101.6), ("test", "length_mm"), 0, True)
                    * 1e-3, tuple(str(c) for c in corners) if corners else None,
                    number(doc, t.get("after_s", 0.3), ("test", "after_s")), support,
                    text(doc, t.get("tyre", "connector"), ("test", "tyre")))
    p = mapping(doc, top.get("processing") or {}, ("processing",),
                ("rate_hz", "cutoff_hz", "order", "max_lag_s"))
    rate = number(doc, p.get("rate_hz", 500.0), ("processing", "rate_hz"), 0, True)
    cutoff = number(doc, p.get("cutoff_hz", 40.0), ("processing", "cutoff_hz"), 0, True)
    if not cutoff < rate / 2:
        raise doc.error(("processing", "cutoff_hz"), f"must be below the Nyquist frequency "
                        f"{rate / 2:g} Hz of rate_hz, got {cutoff:g}")
    order = p.get("order", 4)
    if isinstance(order, bool) or not isinstance(order, int) or not 1 <= order <= 10:
        raise doc.error(("processing", "order"), f"must be a whole number 1..10, got {order!r}")
    max_lag = (number(doc, p["max_lag_s"], ("processing", "max_lag_s"), 0, True)
               if p.get("max_lag_s") is not None else None)
    chans = mapping(doc, top["channels"], ("channels",))
    if not chans:
        raise doc.error(("channels",), "names no channel")
    specs = [_channel(doc, str(name), value, default_tol) for name, value in chans.items()]
    return ChannelMap(tuple(specs), test, rate, cutoff, order, max_lag, str(path))


def _tolerance(doc: YamlDoc, value, path: tuple) -> dict:
    if value is None:
        return {}
    t = mapping(doc, value, path, TOLERANCES)
    out = {}
    for key, v in t.items():
        if key == "r2":
            out[key] = number(doc, v, path + (key,), None, maximum=1.0)
        else:
            out[key] = number(doc, v, path + (key,), 0, True)
    return out


def _channel(doc: YamlDoc, name: str, value, default_tol: dict | None = None) -> ChannelSpec:
    p = ("channels", name)
    c = mapping(doc, value, p, CHANNEL_FIELDS, ("quantity",))
    q = c["quantity"]
    if q not in QUANTITIES:
        raise doc.error(p + ("quantity",), f"unknown quantity {q!r} (one of "
                        f"{', '.join(QUANTITIES)})")
    for key in NEEDS.get(q, ()):
        if key not in c:
            raise doc.error(p, f"a {q} channel needs {key}")
    kw = {}
    if "axis" in c:
        if c["axis"] not in ("x", "y", "z"):
            raise doc.error(p + ("axis",), f"must be x, y or z, got {c['axis']!r}")
        kw["axis"] = c["axis"]
    for key in ("corner", "node"):
        if key in c:
            kw[key] = str(c[key])
    if "member" in c:
        m = c["member"]
        if not isinstance(m, list) or len(m) != 2:
            raise doc.error(p + ("member",), f"must be the tube's two nodes [a, b], got {m!r}")
        kw["member"] = (str(m[0]), str(m[1]))
    if q == "strain":
        kw["position"] = number(doc, c["position"], p + ("position",))
        if kw["position"] > 1:
            raise doc.error(p + ("position",), "must lie in 0..1 (from the member's first "
                            f"node), got {kw['position']:g}")
        kw["gauge_factor"] = number(doc, c["gauge_factor"], p + ("gauge_factor",), 0, True)
        direction = str(c.get("direction", "axial"))
        if direction not in DIRECTIONS:
            raise doc.error(p + ("direction",), f"must be one of {', '.join(DIRECTIONS)}, "
                            f"got {c['direction']!r}")
        kw["direction"] = direction
        if "facing" in c:
            f = c["facing"]
            if not isinstance(f, list) or len(f) != 3:
                raise doc.error(p + ("facing",), "must be a direction [x, y, z] (SAE axes)")
            kw["facing"] = tuple(number(doc, v, p + ("facing", i), None)
                                 for i, v in enumerate(f))
            if not any(kw["facing"]):
                raise doc.error(p + ("facing",), "must not be zero")
    elif "position_mm" in c:
        pos = c["position_mm"]
        if not isinstance(pos, list) or len(pos) != 3:
            raise doc.error(p + ("position_mm",), "must be [x, y, z] in mm (chassis frame)")
        kw["position"] = tuple(number(doc, v, p + ("position_mm", i), None) * 1e-3
                               for i, v in enumerate(pos))
    for key in ("angle_deg", "offset"):
        if key in c:
            kw[key] = number(doc, c[key], p + (key,), None)
    for key in ("scale", "logger_gauge_factor", "weight"):
        if key in c:
            kw[key] = number(doc, c[key], p + (key,), 0, key != "weight")
    if "sign" in c:
        if c["sign"] not in (1, -1):
            raise doc.error(p + ("sign",), f"must be 1 or -1, got {c['sign']!r}")
        kw["sign"] = float(c["sign"])
    if "units" in c:
        try:
            convert([0.0], str(c["units"]), q)
        except InputError as exc:
            raise doc.error(p + ("units",), exc.detail) from None
        kw["units"] = str(c["units"])
    tol = {**(default_tol or {}), **_tolerance(doc, c.get("tolerance"), p + ("tolerance",))}
    kw["tolerance"] = tuple(sorted(tol.items()))
    fit = c.get("fit", q in DYNAMIC)
    if not isinstance(fit, bool):
        raise doc.error(p + ("fit",), f"must be true or false, got {fit!r}")
    return ChannelSpec(name, q, fit=fit, **kw)
