"""articss: linear dynamics of high-speed articulated trainsets, on python-control.

Quick tour::

    import articss
    consist = articss.articulated(10)              # Model II, baseline Table 2-2
    model = articss.lateral_model(consist)         # 98 DOF
    result = articss.critical_speed(model)         # hunting speed, km/h
    point = articss.ModelPoint(n_cars=3).replace(**{"truck.first.conicity": 0.05})
    model3 = point.model()                         # any parameter point -> its model
    sys = model.state_space(300 / 3.6)             # control.StateSpace, named signals
    # any plant over speed, e.g. a loop closed with python-control (V in m/s):
    # articss.critical_speed(lambda V: control.feedback(model.state_space(V, outputs=y), K))

Speeds are m/s in the Python API unless an argument name ends in ``_kmh``.
"""

from .compat import MOVED_MODULES, install_module_moves

#: The public names of the package root and the module each comes from, imported on first
#: use (``articss.critical_speed``, ``from articss import modes``): ``import articss`` and the
#: command line's ``--help`` then load no NumPy, SciPy or python-control until a name needs
#: them. A test keeps ``import articss.cli`` free of them.
_LAZY = {
    "Consist": "consist", "ConsistError": "consist", "articulated": "consist",
    "mixed": "consist",
    "curve": "curving.steady", "min_radius_no_flange": "curving.steady",
    "FirstOrderModel": "models.base", "SecondOrderModel": "models.base",
    "ModelPoint": "models.factory",
    "kinematic_frequency_truck": "models.kinematics",
    "kinematic_frequency_wheelset": "models.kinematics",
    "LateralModel": "models.lateral", "LateralOptions": "models.lateral",
    "lateral_model": "models.lateral",
    "SpeedFamily": "models.speed_families", "speed_family": "models.speed_families",
    "VerticalModel": "models.vertical", "vertical_model": "models.vertical",
    "ParameterError": "parameters", "Parameters": "parameters",
    "load_parameters": "parameters",
    "dropout_frequencies": "ride.dropouts",
    "signal_name": "signals",
    "LongTrainLimit": "stability.long_train", "long_train_limit": "stability.long_train",
    "UnstablePlantError": "stability.margin", "require_stable": "stability.margin",
    "ModalResult": "stability.modal", "Mode": "stability.modal", "modes": "stability.modal",
    "CriticalSpeedResult": "stability.search", "critical_speed": "stability.search",
}

__version__ = "0.1.0"

install_module_moves()

__all__ = [
    "Consist",
    "ConsistError",
    "CriticalSpeedResult",
    "FirstOrderModel",
    "LateralModel",
    "LateralOptions",
    "ModalResult",
    "Mode",
    "ModelPoint",
    "ParameterError",
    "SecondOrderModel",
    "Parameters",
    "articulated",
    "critical_speed",
    "curve",
    "min_radius_no_flange",
    "kinematic_frequency_truck",
    "kinematic_frequency_wheelset",
    "lateral_model",
    "LongTrainLimit",
    "long_train_limit",
    "load_parameters",
    "mixed",
    "modes",
    "nonlinear_model",
    "signal_name",
    "require_stable",
    "UnstablePlantError",
    "SpeedFamily",
    "speed_family",
    "VerticalModel",
    "dropout_frequencies",
    "vertical_model",
]


def __getattr__(name: str):
    # Subpackages are reachable as attributes after ``import articss`` (articss.design,
    # articss.stability ...), imported on first use so that ``import articss`` stays light;
    # an old flat module (articss.longtrain) resolves through its move, with a FutureWarning.
    if name in _LAZY:
        from importlib import import_module

        value = getattr(import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value  # once: later look-ups are plain attributes
        return value
    import importlib
    import pkgutil

    if name == "nonlinear_model":
        # the nonlinear consist (articss.nonlinear) loads the contact package: on first use
        from .nonlinear.model import nonlinear_model

        return nonlinear_model
    if ((name in {m.name for m in pkgutil.iter_modules(__path__)} and not name.startswith("_"))
            or f"{__name__}.{name}" in MOVED_MODULES):
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
