"""hexadyn: dynamics of Stewart–Gough platforms and other six-legged parallel mechanisms.

Import as ``import hexadyn as hd``. The public API:

* geometry and kinematics: :class:`Platform`, :class:`Pose`, :func:`preset`, :func:`presets`
* leg types: :class:`UPSLegs`, :class:`PSSLegs`
* the orthogonal 3-2-1 PSS platform (``preset("liu2012")``): :class:`OrthogonalModel`
  (6-DOF), :class:`PlanarModel`; its tracking control in :mod:`hexadyn.control.liu321`
* dynamics: :class:`BondGraphModel`, :class:`ModelParams`, :class:`PaperLegs`
* two-body legs and MuJoCo export: :class:`TwoBodyLegs`, :func:`to_mjcf`, :func:`mujoco_state`
  (checks: ``hexadyn verify``)
* stability: :func:`eigen_analysis`, :func:`stability_scan`, :func:`stability_grid`,
  :func:`to_statespace`, :func:`table1_points`; the nonlinear model for python-control:
  :func:`to_iosystem`; for any actuator :func:`linearize` (at :func:`hold_state`)
* simulation: :func:`simulate`, :class:`SimulationResult`, input schedules
  :class:`Constant`, :class:`Step`, :class:`Ramp`, :class:`Piecewise`, :class:`TimeSeries`;
  the papers' scenarios :func:`scenario`, :func:`run_scenario`
* identification: :class:`Measurement`, :func:`identify`, :func:`excitation_trajectory`
  (the regressor form: ``BondGraphModel.regressor``)
* control: :mod:`hexadyn.control` (controllers, the compiled sampled loop, user
  :class:`~hexadyn.control.CompiledController`); :func:`point_to_point` minimum-time moves
  :class:`~hexadyn.control.CompiledController`)
* views: :func:`plot_platform` (3-D view at a pose), :func:`animate` (GIF, MP4, HTML)
* studies on Dask (sweeps, Monte Carlo, Sobol indices, design optimisation):
  :class:`Study`, :func:`run_study`, :func:`load_study`; more in :mod:`hexadyn.studies`
* design analyses (docs/design.md): :func:`stiffness`, :func:`workspace`,
  :func:`orientation_workspace`, :func:`load_capacity`, :func:`actuator_requirements`,
  :func:`dexterity_map`
* actuators (docs/actuators.md): :class:`LinearDCMotor`, :class:`BallScrew`,
  :class:`Hydraulic` (:class:`Valve`), :class:`SeriesCompliance`, :class:`IdealForce`
* errors: :class:`HexadynError` and its subclasses
"""

from hexadyn.actuators import (
    BallScrew,
    Hydraulic,
    IdealForce,
    LinearDCMotor,
    SeriesCompliance,
    Valve,
)
from hexadyn.analysis.eigen import EigenAnalysis, eigen_analysis
from hexadyn.analysis.iosystem import to_iosystem
from hexadyn.analysis.operating_point import linearize
from hexadyn.analysis.scan import StabilityScan, stability_grid, stability_scan
from hexadyn.analysis.statespace import to_statespace
from hexadyn.analysis.table1 import table1_points
from hexadyn.control.moves import PointToPoint, point_to_point
from hexadyn.design.dexterity import DexterityMap, dexterity_map
from hexadyn.design.load import LoadCapacityResult, load_capacity
from hexadyn.design.requirements import RequirementsResult, actuator_requirements
from hexadyn.design.stiffness import StiffnessResult, stiffness
from hexadyn.design.workspace import orientation_workspace, workspace
from hexadyn.dynamics import (
    BondGraphModel,
    Energy,
    InverseDynamics,
    ModelParams,
    PaperLegs,
    Power,
)
from hexadyn.dynamics.mjcf import mujoco_state, to_mjcf
from hexadyn.dynamics.orthogonal.model import OrthogonalModel
from hexadyn.dynamics.orthogonal.planar import PlanarModel
from hexadyn.dynamics.payload import Payload
from hexadyn.dynamics.two_body import TwoBodyLegs
from hexadyn.errors import (
    ConfigError,
    GeometryError,
    HexadynError,
    KinematicsError,
    ParameterError,
    SimulationError,
    SingularityError,
    StateError,
    WorkspaceError,
)
from hexadyn.geometry.platform import Platform, Violation
from hexadyn.geometry.presets import preset, presets
from hexadyn.identification.api import (
    ExcitationTrajectory,
    IdentificationResult,
    Measurement,
    excitation_trajectory,
    identify,
)
from hexadyn.kinematics.ik import LegState
from hexadyn.legs import PSSLegs, UPSLegs
from hexadyn.plotting.animation import animate
from hexadyn.plotting.platform_view import plot_platform
from hexadyn.pose import Pose
from hexadyn.simulation.driver import simulate
from hexadyn.simulation.hold import hold_state
from hexadyn.simulation.inputs import Constant, Piecewise, Ramp, Step, TimeSeries
from hexadyn.simulation.result import SimulationResult, StopEvent
from hexadyn.simulation.scenarios import Scenario, run_scenario, scenario
from hexadyn.studies import Study, load_study, run_study

__version__ = "0.1.0"

__all__ = [
    "BallScrew",
    "Hydraulic",
    "IdealForce",
    "LinearDCMotor",
    "SeriesCompliance",
    "Valve",
    "PointToPoint",
    "point_to_point",
    "TwoBodyLegs",
    "Payload",
    "to_mjcf",
    "mujoco_state",
    "BondGraphModel",
    "Energy",
    "InverseDynamics",
    "ModelParams",
    "PaperLegs",
    "Power",
    "ConfigError",
    "GeometryError",
    "HexadynError",
    "KinematicsError",
    "LegState",
    "OrthogonalModel",
    "PSSLegs",
    "ParameterError",
    "PlanarModel",
    "Platform",
    "Pose",
    "SimulationError",
    "SingularityError",
    "StateError",
    "UPSLegs",
    "Violation",
    "WorkspaceError",
    "preset",
    "presets",
    "EigenAnalysis",
    "StabilityScan",
    "eigen_analysis",
    "stability_grid",
    "stability_scan",
    "table1_points",
    "to_statespace",
    "to_iosystem",
    "linearize",
    "Constant",
    "Piecewise",
    "Ramp",
    "Scenario",
    "SimulationResult",
    "Step",
    "StopEvent",
    "TimeSeries",
    "hold_state",
    "run_scenario",
    "scenario",
    "simulate",
    "animate",
    "plot_platform",
    "Study",
    "load_study",
    "run_study",
    "ExcitationTrajectory",
    "IdentificationResult",
    "Measurement",
    "excitation_trajectory",
    "identify",
    "DexterityMap",
    "LoadCapacityResult",
    "RequirementsResult",
    "StiffnessResult",
    "actuator_requirements",
    "dexterity_map",
    "load_capacity",
    "orientation_workspace",
    "stiffness",
    "workspace",
]
