"""Controllers: references, rate estimates, batch-first control laws, the RBF compensator u_e,
and the registry of controller types (PD, fixed and varying fuzzy PD, the joint-space baselines:
PID, PD with gravity or friction feedforward, computed torque, sliding mode; a user's law) that
experiment configs name. A law that needs the robot's model names its terms
(:mod:`mrrsim.control.model_terms`), and the loop supplies them.

Each law mrrsim ships is written once, as its compiled kernel (:mod:`mrrsim.control.kernels`);
its class packs its parameters and state into a public workspace. Pure numerics and their config
entries: nothing here knows MuJoCo, so a controller runs the same in the simulator and on a
robot (see :class:`TrackingController`).
"""

from mrrsim.control.laws import ControlLaw, JointState
from mrrsim.control.runner import KernelLaw
from mrrsim.control.workspace import Workspace
from mrrsim.control.pd import PD, PDController
from mrrsim.control.fuzzy_pd import FuzzyPD
from mrrsim.control.fuzzy_controllers import FixedFuzzyController, MembershipConfig, VaryingFuzzyController
from mrrsim.control.custom import CustomController
from mrrsim.control.baseline import JointLaw
from mrrsim.control.pid import PIDController
from mrrsim.control.pd_model import PDFrictionController, PDGravityController
from mrrsim.control.computed_torque import ComputedTorqueController
from mrrsim.control.sliding_mode import SlidingModeController
from mrrsim.control.model_terms import TERMS, ControllerModel, ModelScale
from mrrsim.control.compensator import CompensatorConfig, RBFBasis, RBFCompensator
from mrrsim.control.registry import (
    CONTROLLERS,
    ControllerRow,
    ControllerType,
    controller_type,
    register_controller,
    validate_controller,
)
from mrrsim.control.schema import ControllerConfig, PerJoint, TuningConfig, per_joint
from mrrsim.control.stack import Stack
from mrrsim.control.rate import RATE_ESTIMATORS, RateFilter, rate_filter
from mrrsim.control.reference import MultiSine, PointToPoint, Reference, sine
from mrrsim.control.tracking import TrackingController

__all__ = [
    "CONTROLLERS",
    "CompensatorConfig",
    "ComputedTorqueController",
    "ControllerModel",
    "JointLaw",
    "ModelScale",
    "PDFrictionController",
    "PDGravityController",
    "PIDController",
    "SlidingModeController",
    "TERMS",
    "PD",
    "ControlLaw",
    "ControllerConfig",
    "ControllerRow",
    "ControllerType",
    "PerJoint",
    "CustomController",
    "FixedFuzzyController",
    "FuzzyPD",
    "JointState",
    "KernelLaw",
    "MembershipConfig",
    "MultiSine",
    "PDController",
    "PointToPoint",
    "RBFBasis",
    "RBFCompensator",
    "RATE_ESTIMATORS",
    "RateFilter",
    "rate_filter",
    "Reference",
    "Stack",
    "TrackingController",
    "TuningConfig",
    "VaryingFuzzyController",
    "Workspace",
    "controller_type",
    "per_joint",
    "register_controller",
    "sine",
    "validate_controller",
]
