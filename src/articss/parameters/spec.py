"""The parameter keys of articss: every base key's unit, description and rule, the Model II
end-truck keys that inherit from an inner key, the keys of the conventional and coupler
sections, and the keys that may be overridden per car, truck and joint.

The tables are data: :mod:`articss.parameters` validates parameter sets against them.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

__all__ = ["SPEC", "UNITS", "INHERIT", "SECTION_SPEC", "CAR_KEYS", "TRUCK_KEYS", "JOINT_KEYS",
           "ELEMENT_KEYS", "BASE_KEYS", "OPTION_KEYS"]

# key -> (unit, description, rule) with rule "pos" (> 0), "nonneg" (>= 0) or "any".
_SPEC: dict[str, tuple[str, str, str]] = {
    "m_c": ("kg", "car body mass", "pos"),
    "m_t": ("kg", "truck frame mass", "pos"),
    "m_w": ("kg", "wheelset mass", "pos"),
    "m_j": ("kg", "articulation joint mass", "nonneg"),
    "i_cx": ("kg m^2", "car body roll inertia", "pos"),
    "i_cz": ("kg m^2", "car body yaw inertia", "pos"),
    "i_cy": ("kg m^2", "car body pitch inertia", "pos"),
    "i_tx": ("kg m^2", "truck frame roll inertia", "pos"),
    "i_tz": ("kg m^2", "truck frame yaw inertia", "pos"),
    "i_ty": ("kg m^2", "truck frame pitch inertia", "pos"),
    "i_wx": ("kg m^2", "wheelset roll inertia", "pos"),
    "i_wy": ("kg m^2", "wheelset spin inertia", "pos"),
    "i_wz": ("kg m^2", "wheelset yaw inertia", "pos"),
    "k_px": ("N/m", "primary longitudinal stiffness per axle box", "nonneg"),
    "k_py": ("N/m", "primary lateral stiffness per axle box", "nonneg"),
    "k_pz": ("N/m", "primary vertical stiffness per axle box", "nonneg"),
    "c_px": ("N s/m", "primary longitudinal damping per axle box", "nonneg"),
    "c_py": ("N s/m", "primary lateral damping per axle box", "nonneg"),
    "c_pz": ("N s/m", "primary vertical damping per axle box", "nonneg"),
    "k_sy": ("N/m", "joint-to-truck lateral stiffness", "nonneg"),
    "c_sy": ("N s/m", "joint-to-truck lateral damping", "nonneg"),
    "k_sz": ("N/m", "secondary vertical stiffness per spring", "nonneg"),
    "c_sz": ("N s/m", "secondary vertical damping per damper", "nonneg"),
    "k_jtf": ("N m/rad", "female joint-to-truck yaw stiffness", "nonneg"),
    "k_jtm": ("N m/rad", "male joint-to-truck yaw stiffness", "nonneg"),
    "c_jtf": ("N m s/rad", "female joint-to-truck yaw damping", "nonneg"),
    "c_jtm": ("N m s/rad", "male joint-to-truck yaw damping", "nonneg"),
    # Read by the series-damper model only (articss.models.series_dampers); 0: none.
    "k_series_yaw": ("N m/rad", "stiffness in series with each yaw damper (0: none)",
                     "nonneg"),
    "k_series_pz": ("N/m", "stiffness in series with each primary vertical damper, per axle "
                    "box (0: none)", "nonneg"),
    "k_s": ("N/m", "joint-to-truck vertical stiffness", "nonneg"),
    "c_s": ("N s/m", "joint-to-truck vertical damping", "nonneg"),
    "k_cx": ("N m/rad", "inter-car roll stiffness", "nonneg"),
    "c_cx": ("N m s/rad", "inter-car roll damping", "nonneg"),
    "k_cz": ("N m/rad", "inter-car yaw stiffness", "nonneg"),
    "c_cz": ("N m s/rad", "inter-car yaw damping", "nonneg"),
    "k_cy": ("N m/rad", "inter-car pitch stiffness", "nonneg"),
    "c_cy": ("N m s/rad", "inter-car pitch damping", "nonneg"),
    "f11": ("N", "lateral creep coefficient per wheel", "nonneg"),
    "f12": ("N m", "lateral-spin creep coefficient per wheel", "any"),
    "f22": ("N m^2", "spin creep coefficient per wheel", "nonneg"),
    "f33": ("N", "longitudinal creep coefficient per wheel", "nonneg"),
    "conicity": ("-", "effective conicity", "nonneg"),
    "delta": ("-", "contact angle coefficient", "any"),
    "gamma": ("-", "roll angle coefficient", "any"),
    "delta0": ("rad", "contact angle offset", "any"),
    "w_app": ("N", "applied load W_app of a wheelset: the sum over its two wheels (eq. 2-5)",
              "nonneg"),
    "r0": ("m", "centred rolling radius", "pos"),
    "a": ("m", "track semi-gauge", "pos"),
    "b": ("m", "primary suspension lateral semi-distance", "pos"),
    "p": ("m", "secondary suspension lateral semi-distance", "pos"),
    "s_f": ("m", "car cg to front joint", "pos"),
    "s_r": ("m", "car cg to rear joint", "pos"),
    "d_f": ("m", "truck cg to front wheelset", "pos"),
    "d_r": ("m", "truck cg to rear wheelset", "pos"),
    "h3": ("m", "joint lateral suspension height above truck cg", "any"),
    "h4": ("m", "primary lateral suspension depth below truck cg", "any"),
    "a_tf": ("m", "truck cg to front secondary vertical spring", "nonneg"),
    "a_tr": ("m", "truck cg to rear secondary vertical spring", "nonneg"),
    "c_f": ("m", "printed c_f of Table 2-2 (vertical geometry)", "nonneg"),
    "c_r": ("m", "printed c_r of Table 2-2 (vertical geometry)", "nonneg"),
    "h_floor": ("m", "car-body floor height above the model's car-body cg, the joint level "
                "r0 + h4 + h3 (negative: below)", "any"),
    "s_end": ("m", "end car cg to its conventional end truck (Model II)", "pos"),
    "w_app_end": ("N", "applied load W_app of a wheelset (both wheels) on Model II end trucks",
                  "nonneg"),
    "m_j_end": ("kg", "mass at the outer end point of a Model II end car", "nonneg"),
    # Steady-state curving only (articss.curving); not in the report.
    "flange_clearance": ("m", "wheelset lateral play to flange contact, per side", "pos"),
    "cant_base": ("m", "rail-centre distance over which cant is measured", "pos"),
}

# Optional end-truck connection keys of Model II: absent means "same as the inner key".
INHERIT: dict[str, str] = {
    "k_sy_end": "k_sy",
    "c_sy_end": "c_sy",
    "k_yaw_end": "k_jtm",
    "c_yaw_end": "c_jtm",
    "k_sz_end": "k_sz",
    "c_sz_end": "c_sz",
    "h3_end": "h3",
    "k_s_end": "k_s",
    "c_s_end": "c_s",
}
for _k, _parent in INHERIT.items():
    _u, _d, _r = _SPEC[_parent]
    _SPEC[_k] = (_u, f"Model II end-truck connection: {_d}", _r)

SECTION_SPEC: dict[str, dict[str, tuple[str, str, str]]] = {
    "conventional": {
        "m_c": ("kg", "conventional body mass", "pos"),
        "i_cx": ("kg m^2", "conventional body roll inertia", "pos"),
        "i_cz": ("kg m^2", "conventional body yaw inertia", "pos"),
        "i_cy": ("kg m^2", "conventional body pitch inertia", "pos"),
        "s_t": ("m", "body cg to each truck centre", "pos"),
        "l_end": ("m", "body cg to its coupler", "pos"),
        "k_sy": ("N/m", "secondary lateral stiffness per truck", "nonneg"),
        "c_sy": ("N s/m", "secondary lateral damping per truck", "nonneg"),
        "k_yaw": ("N m/rad", "secondary yaw stiffness per truck", "nonneg"),
        "c_yaw": ("N m s/rad", "yaw damping per truck", "nonneg"),
        "k_sz": ("N/m", "secondary vertical stiffness per spring", "nonneg"),
        "c_sz": ("N s/m", "secondary vertical damping per damper", "nonneg"),
        "w_app": ("N", "applied load W_app of a wheelset (both wheels, eq. 2-5)", "nonneg"),
    },
    "coupler": {
        "k_y": ("N/m", "coupler lateral stiffness", "nonneg"),
        "c_y": ("N s/m", "coupler lateral damping", "nonneg"),
        "k_yaw": ("N m/rad", "coupler yaw stiffness", "nonneg"),
        "c_yaw": ("N m s/rad", "coupler yaw damping", "nonneg"),
        "k_z": ("N/m", "coupler vertical stiffness", "nonneg"),
        "c_z": ("N s/m", "coupler vertical damping", "nonneg"),
        "l_overhang": ("m", "end truck centre to coupler face", "nonneg"),
    },
}

#: Keys that may be overridden per car, per truck and per joint.
CAR_KEYS = frozenset(
    "m_c i_cx i_cz i_cy s_f s_r c_f c_r k_cx c_cx k_cz c_cz k_cy c_cy h_floor".split()
)
TRUCK_KEYS = frozenset(
    (
        "m_t m_w i_tx i_tz i_ty i_wx i_wy i_wz k_px k_py k_pz c_px c_py c_pz k_sy c_sy "
        "k_sz c_sz k_jtf k_jtm c_jtf c_jtm k_series_yaw k_series_pz k_s c_s f11 f12 f22 f33 "
        "conicity delta gamma delta0 w_app r0 a b p d_f d_r h3 h4 a_tf a_tr"
    ).split()
)
JOINT_KEYS = frozenset({"m_j"})
ELEMENT_KEYS = {"car": CAR_KEYS, "truck": TRUCK_KEYS, "joint": JOINT_KEYS}

BASE_KEYS = frozenset(k for k in _SPEC if k not in INHERIT)
#: Keys of an element option that the pure-damper models do not read (their derivatives are
#: zero by construction; :mod:`articss.models.series_dampers` reads them).
OPTION_KEYS = frozenset({"k_series_yaw", "k_series_pz"})
UNITS: Mapping[str, str] = MappingProxyType({k: v[0] for k, v in _SPEC.items()})
#: Every base key: ``(unit, description, rule)``, rule ``"pos"`` (> 0), ``"nonneg"`` (>= 0)
#: or ``"any"``.
SPEC: Mapping[str, tuple[str, str, str]] = MappingProxyType(_SPEC)
