"""The schema of a scenario's ``task.yaml``: every constant of an experiment in one typed place.

A scenario is a MuJoCo scene (``scene.xml``) plus this file: the decision timing, the arena's
placement region, the tagged objects and how they are placed, the tasks (reach an object,
possibly holding a fitting item) and their order as stages, the rule penalties, the score and
the shaped reward for flat agents, and the ray fan. Unknown keys are errors (``extra=forbid``),
as in ML-Agents' trainer settings. The experiments follow section 5 of the MDRL-BT paper.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]
Probability = Annotated[float, Field(ge=0, le=1)]
Interval = Annotated[list[float], Field(min_length=2, max_length=2)]


class Strict(BaseModel):
    # inf and nan are refused everywhere: an infinite time limit or radius never ends an
    # episode, and nan compares false with every bound
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class AgentSpec(Strict):
    """The agent body of the scene: ``radius`` is its footprint for wall contact and placement."""

    body: str = "agent"
    radius: PositiveFloat = 0.35
    thrust: PositiveFloat = 1.0
    """Control value of the thrust actuator for the forward/backward actions (ctrl units)."""
    turn: PositiveFloat = 1.0
    """Control value of the turn actuator for the turn left/right actions (ctrl units)."""


class PlacementSpec(Strict):
    """Where random placement may put things: an axis-aligned region, minus the walls."""

    x: Interval
    y: Interval
    wall_clearance: NonNegativeFloat = 0.1
    """Extra gap kept between a placed footprint and any wall."""
    min_agent_distance: NonNegativeFloat = 2.0
    """No object starts closer than this to the agent's centre."""
    max_tries: Annotated[int, Field(gt=0)] = 64

    @field_validator("x", "y")
    @classmethod
    def _ordered(cls, interval: list[float]) -> list[float]:
        if interval[0] >= interval[1]:
            raise ValueError("must be [low, high] with low < high")
        return interval


class MotionSpec(Strict):
    """An object that moves by itself (experiment 3's criminal): it wanders slowly, turning at
    random, and flees straight away from the agent once the agent comes within a distance."""

    wander_speed: NonNegativeFloat
    flee_speed: NonNegativeFloat
    flee_distance: NonNegativeFloat
    turn_std: NonNegativeFloat = 0.3
    """Standard deviation of the random heading change per decision, in radians."""


class ObjectSpec(Strict):
    """A tagged object. Its MJCF body (``body``, by default the object's name) must be a mocap
    body: the task code moves it, and hides it (far below the floor) when absent or used."""

    tag: str
    body: str | None = None
    radius: PositiveFloat = 0.4
    """Footprint for placement (no overlaps, clear of walls)."""
    reach_radius: PositiveFloat = 1.0
    """The agent reaches the object when its centre comes this close to the object's."""
    presence: Probability = 1.0
    """Chance the object is present at a reset (experiment 3: 0.5 for victims, fires and
    extinguishers)."""
    placement: Literal["random", "fixed"] = "random"
    item: bool = False
    """Reaching an item picks it up: it vanishes and is held until the episode ends."""
    fits: list[str] = Field(default_factory=list)
    """For items: the objects it works on (an extinguisher's fires)."""
    motion: MotionSpec | None = None


class TaskSpec(Strict):
    """A task: reach an object (save a victim, put out a fire, catch a criminal, enter a door).

    ``needs_item``: it completes only while holding an item that fits the object; a task
    whose object is absent, or that needs an item of which none fitting is present, is not
    required in that episode. ``stage``: tasks of stage k can complete only once every
    required task of a lower stage is done."""

    reach: str
    needs_item: bool = False
    stage: Annotated[int, Field(ge=0)] = 0


class PenaltySpec(Strict):
    """Score points (and reward, scaled by ``RewardSpec.violation``) lost per onset."""

    wall_contact: NonNegativeFloat = 1.0
    hazard: NonNegativeFloat = 0.0
    """Coming within ``RulesSpec.hazard_radius`` of an object that needs an item while
    holding none that fits it (experiment 2: near the fire without the extinguisher)."""
    wrong_item: NonNegativeFloat = 0.0
    """Reaching an object that needs an item holding only items that do not fit it."""
    order: NonNegativeFloat = 0.0
    """Reaching a task's object before its stage is open."""


class RulesSpec(Strict):
    hazard_radius: PositiveFloat = 1.5
    wall_contact_margin: NonNegativeFloat = 0.02
    """The agent touches a wall when its footprint comes this close to it."""


class RewardSpec(Strict):
    """The shaped reward of a flat agent (the gym environment); trees use their own."""

    task_completed: float = 1.0
    all_completed: float = 0.0
    item_picked: float = 0.0
    per_decision: float = 0.0
    wall_contact: float = -0.1
    violation: float = -0.01
    """Multiplies each violation's score penalty."""
    progress: float | None = None
    """Not for the flat agent: per metre a ``Learn`` node with a target moves toward it (the
    default of its ``progress_reward``); None: scaled to the placement area
    (``mdrlbt.learning.defaults.PROGRESS_PER_HALF_EXTENT``)."""


class RaySpec(Strict):
    """A ray fan like ML-Agents' RayPerceptionSensor: ``2 * rays_per_direction + 1`` rays from
    ``-max_ray_degrees`` to ``+max_ray_degrees`` about the heading, ordered as ML-Agents orders
    them (from one side to the other, the centre ray in the middle)."""

    rays_per_direction: Annotated[int, Field(ge=0, le=50)] = 5
    """At most 50, as ML-Agents' RayPerceptionSensor allows (each ray is cast every step)."""
    max_ray_degrees: Annotated[float, Field(ge=0, le=180)] = 70.0
    length: PositiveFloat = 12.0
    height: float = 0.3
    detectable_tags: Annotated[list[str], Field(min_length=1)]


class GymSpec(Strict):
    observations: list[str] = Field(default_factory=lambda: ["rays", "self", "tasks", "targets"])


class TaskConfig(Strict):
    """The whole ``task.yaml`` of a scenario."""

    scenario: str
    scene: str = "scene.xml"
    substeps: Annotated[int, Field(gt=0)] = 5
    """Physics steps per decision (the scene's timestep times this is the decision period)."""
    time_limit: PositiveFloat
    agent: AgentSpec = AgentSpec()
    placement: PlacementSpec
    objects: Annotated[dict[str, ObjectSpec], Field(min_length=1)]
    tasks: Annotated[dict[str, TaskSpec], Field(min_length=1)]
    points: PositiveFloat = 100.0
    penalties: PenaltySpec = PenaltySpec()
    rules: RulesSpec = RulesSpec()
    reward: RewardSpec = RewardSpec()
    rays: RaySpec
    gym: GymSpec = GymSpec()

    def item_names(self) -> list[str]:
        return [name for name, spec in self.objects.items() if spec.item]
