# Experiment 3 of the MDRL-BT paper (section 5.1): a larger arena with interior walls. Save
# the victims and put out the fires (stage 0, any order among them), then catch the criminal
# (stage 1), then enter the door (stage 2). Each victim, fire and extinguisher is present with
# probability 0.5 at a reset (2^8 = 256 situations). extinguisher1 fits fire1 only,
# extinguisher2 fire2 only, extinguisher3 both; a fire with no fitting extinguisher present is
# not required. The criminal wanders slowly and flees when the agent comes within 3 m.
# Rule violations: reaching a fire holding only extinguishers that do not fit it
# (`wrong_item`), reaching a task's object before its stage (`order`); coming near a fire
# without a fitting extinguisher is a `hazard`. Each costs points at its onset.
# A decision every 5 physics steps of 0.02 s (0.1 s).
scenario: fire_rescue_3
scene: scene.xml
substeps: 5
time_limit: 60.0
agent: {body: agent, radius: 0.35, thrust: 1.0, turn: 1.0}
placement:
  x: [-9.5, 9.5]
  y: [-9.5, 9.5]
  wall_clearance: 0.1
  min_agent_distance: 2.0
objects:
  victim1: {tag: victim, radius: 0.4, reach_radius: 1.0, presence: 0.5}
  victim2: {tag: victim, radius: 0.4, reach_radius: 1.0, presence: 0.5}
  victim3: {tag: victim, radius: 0.4, reach_radius: 1.0, presence: 0.5}
  fire1: {tag: fire1, radius: 0.4, reach_radius: 1.0, presence: 0.5}
  fire2: {tag: fire2, radius: 0.4, reach_radius: 1.0, presence: 0.5}
  extinguisher1:
    {tag: extinguisher1, radius: 0.3, reach_radius: 1.0, presence: 0.5, item: true, fits: [fire1]}
  extinguisher2:
    {tag: extinguisher2, radius: 0.3, reach_radius: 1.0, presence: 0.5, item: true, fits: [fire2]}
  extinguisher3:
    tag: extinguisher3
    radius: 0.3
    reach_radius: 1.0
    presence: 0.5
    item: true
    fits: [fire1, fire2]
  criminal:
    tag: criminal
    radius: 0.4
    reach_radius: 1.0
    motion: {wander_speed: 0.3, flee_speed: 0.9, flee_distance: 3.0, turn_std: 0.3}
  door: {tag: door, radius: 0.8, reach_radius: 1.2, placement: fixed}
tasks:
  save_victim1: {reach: victim1, stage: 0}
  save_victim2: {reach: victim2, stage: 0}
  save_victim3: {reach: victim3, stage: 0}
  put_out_fire1: {reach: fire1, needs_item: true, stage: 0}
  put_out_fire2: {reach: fire2, needs_item: true, stage: 0}
  catch_criminal: {reach: criminal, stage: 1}
  enter_door: {reach: door, stage: 2}
points: 100.0
penalties:
  wall_contact: 1.0
  hazard: 2.0
  wrong_item: 5.0
  order: 5.0
rules:
  hazard_radius: 1.5
  wall_contact_margin: 0.02
reward:
  task_completed: 1.0
  all_completed: 1.0
  item_picked: 0.3
  per_decision: -0.0005
  wall_contact: -0.1
  violation: -0.1
rays:
  rays_per_direction: 7
  max_ray_degrees: 90.0
  length: 15.0
  height: 0.3
  detectable_tags:
    [wall, victim, fire1, fire2, extinguisher1, extinguisher2, extinguisher3, criminal, door]
gym:
  observations: [rays, self, tasks, targets]
