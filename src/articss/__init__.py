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
from .consist import Consist, ConsistError, articulated, mixed
from .curving.steady import curve, min_radius_no_flange
from .models.base import FirstOrderModel, SecondOrderModel
from .models.factory import ModelPoint
from .models.kinematics import kinematic_frequency_truck, kinematic_frequency_wheelset
from .models.lateral import LateralModel, LateralOptions, lateral_model
from .models.speed_families import SpeedFamily, speed_family
from .models.vertical import VerticalModel, vertical_model
from .parameters import ParameterError, Parameters, load_parameters
from .ride.dropouts import dropout_frequencies
from .signals import signal_name
from .stability.long_train import LongTrainLimit, long_train_limit
from .stability.modal import ModalResult, Mode, modes
from .stability.search import CriticalSpeedResult, critical_speed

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
