"""Scenario schema, the common part: strict records, number types, limits and every fixed
choice set (enums) the scenario sections use."""

from __future__ import annotations

import enum
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

# Numbers are strict: a YAML string such as "8" is a type error, not a silent conversion.
PositiveFloat = Annotated[float, Field(strict=True, gt=0)]
NonNegativeFloat = Annotated[float, Field(strict=True, ge=0)]

#: Fewest time steps per period of the highest drive frequency. Below ~20 the zero-order-hold
#: of the drive and the integrator's phase error exceed 0.1 dB (see bench/integrator_error.py).
MIN_STEPS_PER_PERIOD = 20
#: Most time steps one time-domain run may take (per drive input and multisine run): 27x the
#: longest shipped run (a lumped chain's 80 sine dwells, 1.8e6 steps); beyond it a run takes
#: days and its per-step bookkeeping gigabytes (a run-up's frame selection holds a few
#: values per step).
MAX_TIME_STEPS = 50_000_000


#: Most cells along one side of a plate mesh (``model.plate.mesh``, or what ``cells`` implies).
MAX_PLATE_MESH = 200
#: Most spring-dashpot points of an elastic edge set (``elastic.normal_points``,
#: ``inplane_points``): one per edge vertex of the finest mesh allowed, 4 x MAX_PLATE_MESH.
MAX_EDGE_POINTS = 4 * MAX_PLATE_MESH


class Strict(BaseModel):
    """Base for every scenario section: unknown keys are errors, records are frozen, numbers
    are finite (inf and nan are errors)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Integrator(str, enum.Enum):
    """MuJoCo integrators satsim allows (flex elasticity needs Euler, RK4 or discrete)."""

    EULER = "Euler"
    RK4 = "RK4"
    IMPLICIT = "implicit"
    IMPLICITFAST = "implicitfast"
    DISCRETE = "discrete"


class Method(str, enum.Enum):
    """The built-in values of ``analysis.method`` (declared in ``schema``; any method declared
    in ``satsim.scenario.methods`` is allowed)."""

    SINE_DWELL = "sine_dwell"
    FREQUENCY_DOMAIN = "frequency_domain"
    MULTISINE = "multisine"  # all lines at once, periodic (analysis.multisine)
    RUN_UP = "run_up"  # wheel speed sweep with imbalance excitation (analysis.run_up)
    SPEED_MAP = "speed_map"  # steady response to the wheels' disturbances vs speed


class ExcitationKind(str, enum.Enum):
    """What drives the model."""

    UNIT_FORCE = "unit_force"  # the paper's unit forces at the drive inputs (FRF methods)
    IMBALANCE = "imbalance"  # wheel imbalance loads (run_up)


class InitialState(str, enum.Enum):
    """Where each dwell starts."""

    LINEAR_STEADY_STATE = "linear_steady_state"
    REST = "rest"


class Axis(str, enum.Enum):
    X = "x"
    Y = "y"
    Z = "z"


class Mount(enum.StrEnum):
    """What carries an isolator model's wheel."""

    ISOLATOR = "isolator"  # the hexapod's legs
    RIGID = "rigid"  # the platform fixed to the ground


class BottomJoint(enum.StrEnum):
    """How the cube's bottom plate is joined to the side plates."""

    RIGID = "rigid"  # shared edge vertices
    ELASTIC = "elastic"  # the elastic spring-dashpots only


class Spacing(enum.StrEnum):
    """Spacing of a grid of values between two ends."""

    LINEAR = "linear"
    LOG = "log"


class MultisinePhases(enum.StrEnum):
    """Phases of a multisine's lines."""

    SCHROEDER = "schroeder"
    RANDOM = "random"  # seeded


class ProfileKind(enum.StrEnum):
    """Shape of a run-up's speed profile."""

    LINEAR = "linear"  # a constant acceleration ramp
    STEPPED = "stepped"  # speed plateaus


class SpeedControl(enum.StrEnum):
    """How a run-up's wheel speed is made."""

    PRESCRIBED = "prescribed"
    TORQUE = "torque"


class MotorReaction(enum.StrEnum):
    """Where a run-up motor's feedforward torque reacts (RunUp)."""

    STRUCTURE = "structure"
    INERTIAL = "inertial"


class Boundary(str, enum.Enum):
    """Plate edge condition."""

    FREE = "free"
    SIMPLY_SUPPORTED = "simply_supported"
    CLAMPED = "clamped"
    ELASTIC = "elastic"


class ImbalanceMethod(str, enum.Enum):
    """How imbalance loads are made."""

    APPLIED = "applied"  # forces/torques computed each step from the wheel's angle and speed
    PHYSICAL = "physical"  # rotor with an offset mass and a product of inertia; MuJoCo makes them
