"""The thesis' turbulence tables by `fflight report` key, and one run's view against them.

Table 5.2 (L1714-L1723): the conventional controllers (the leader's keys), by turbulence level.
Table 6.1 (L2091-L2108): formation-hold with the rudder and differential-thrust filters, by level
and (eta, zeta) [b]. Table 6.2 (L2116-L2128): moderate turbulence, by filter mode and (eta, zeta).
Standard deviations over 15 minutes; separations in wingspans, surfaces in deg, thrust in kN.
"""
from __future__ import annotations

from ..config import FflightError

__all__ = ["TABLE_5_2", "TABLE_6_1", "TABLE_6_2", "table_rows"]

TABLE_5_2 = {
    "leader_altitude_std_b": {"light": 0.003, "moderate": 0.073, "severe": 0.239},
    "leader_airspeed_std_b_s": {"light": 0.001, "moderate": 0.022, "severe": 0.092},
    "leader_cross_track_std_b": {"light": 0.005, "moderate": 0.101, "severe": 0.462},
    "leader_aileron_std_deg": {"light": 0.380, "moderate": 8.622, "severe": 17.1024},
    "leader_rudder_std_deg": {"light": 0.023, "moderate": 1.675, "severe": 18.925},
    "leader_elevator_std_deg": {"light": 0.017, "moderate": 0.405, "severe": 1.363},
    "leader_thrust_std_kN": {"light": 1.540, "moderate": 31.991, "severe": 83.326},
}

#: the follower's keys in the column order of Tables 6.1 and 6.2
FOLLOWER_KEYS = ("eta_std_b", "zeta_std_b", "xi_std_b", "aileron_std_deg", "rudder_std_deg", "elevator_std_deg",
                 "follower_thrust_std_kN", "diff_thrust_std_kN")


def _rows(printed: dict) -> dict:
    return {point: dict(zip(FOLLOWER_KEYS, values)) for point, values in printed.items()}


TABLE_6_1 = {
    "light": _rows({
        (1.0, 0.0): (0.002, 0.005, 0.008, 0.413, 0.316, 0.017, 1.628, 0.070),
        (1.0, 0.25): (0.005, 0.006, 0.006, 0.493, 0.341, 0.018, 1.638, 0.447),
        (1.0, -0.25): (0.004, 0.004, 0.005, 0.488, 0.332, 0.017, 1.641, 0.074),
        (1.25, 0.0): (0.002, 0.005, 0.005, 0.464, 0.326, 0.017, 1.620, 0.110),
        (1.5, 0.0): (0.002, 0.005, 0.003, 0.478, 0.328, 0.017, 1.617, 0.072),
        (2.0, 0.0): (0.002, 0.005, 0.002, 0.480, 0.330, 0.017, 1.620, 0.050)}),
    "moderate": _rows({
        (1.0, 0.0): (0.072, 0.126, 0.075, 10.095, 6.924, 0.402, 34.407, 1.009),
        (1.0, 0.25): (0.077, 0.129, 0.087, 11.030, 7.393, 0.434, 23.348, 5.745),
        (1.0, -0.25): (0.099, 0.103, 0.074, 11.045, 7.342, 0.408, 34.339, 1.365),
        (1.25, 0.0): (0.050, 0.125, 0.068, 10.293, 7.328, 0.403, 34.660, 2.748),
        (1.5, 0.0): (0.054, 0.123, 0.061, 10.478, 7.350, 0.403, 34.597, 1.414),
        (2.0, 0.0): (0.054, 0.122, 0.057, 10.561, 7.350, 0.403, 34.446, 1.000)}),
}

#: by the scenario's complementary_filter mode; without differential thrust the table prints no delta_T
TABLE_6_2 = {
    "off": _rows({(1.25, 0.0): (0.057, 0.124, 0.061, 8.242, 5.85, 0.390, 35.330),
                  (2.0, 0.0): (0.055, 0.121, 0.055, 8.579, 5.823, 0.390, 34.488)}),
    "rudder": _rows({(1.25, 0.0): (0.054, 0.124, 0.060, 10.144, 7.223, 0.400, 34.746),
                     (2.0, 0.0): (0.054, 0.121, 0.058, 10.521, 7.368, 0.403, 34.680)}),
    "rudder_thrust": {p: TABLE_6_1["moderate"][p] for p in ((1.25, 0.0), (2.0, 0.0))},
}

#: how far [b] a run's mean separation may be from a table row's and still be that row
ROW_TOLERANCE_B = 0.05


def _row(rows: dict, rep: dict, name: str) -> dict:
    eta, zeta = rep["eta_mean_b"], rep["zeta_mean_b"]
    point = min(rows, key=lambda p: (p[0] - eta) ** 2 + (p[1] - zeta) ** 2)
    if max(abs(point[0] - eta), abs(point[1] - zeta)) > ROW_TOLERANCE_B:
        listed = ", ".join(f"({e:g}, {z:g})" for e, z in rows)
        raise FflightError(f"the run flew at (eta, zeta) = ({eta:.3f}, {zeta:.3f}) b, not at a row of {name} "
                           f"({listed})")
    return rows[point]


def table_rows(table: str, rep: dict, meta: dict) -> list[dict]:
    """[{entry, thesis, run, ratio}] of ``table`` ('5.2', '6.1', '6.2') for a run's report ``rep`` and
    its 'fflight' metadata ``meta`` (turbulence level, complementary_filter mode)."""
    level = meta.get("turbulence")
    if table == "5.2":
        if level not in ("light", "moderate", "severe"):
            raise FflightError(f"Table 5.2 is light, moderate and severe turbulence; the run's is '{level}'")
        row = {key: col[level] for key, col in TABLE_5_2.items()}
    else:
        mode = meta.get("complementary_filter")
        if mode is None:
            raise FflightError("the recording's metadata names no complementary_filter mode")
        if table == "6.1":
            if level not in TABLE_6_1:
                raise FflightError(f"Table 6.1 is light and moderate turbulence; the run's is '{level}'")
            if mode != "rudder_thrust":
                raise FflightError(f"Table 6.1 has the rudder and differential-thrust filters; the run's is '{mode}'")
            row = _row(TABLE_6_1[level], rep, "Table 6.1")
        else:
            if level != "moderate":
                raise FflightError(f"Table 6.2 is moderate turbulence; the run's is '{level}'")
            row = _row(TABLE_6_2[mode], rep, f"Table 6.2 ({mode})")
    return [{"entry": key, "thesis": thesis, "run": rep[key], "ratio": rep[key] / thesis}
            for key, thesis in row.items()]
