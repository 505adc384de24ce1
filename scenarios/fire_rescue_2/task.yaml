# Experiment 2 of the MDRL-BT paper (section 5.1): experiment 1's arena plus an extinguisher.
# The tasks come in a fixed order (stages): save the victim, then put out the fire, then catch
# the criminal. Reaching the extinguisher picks it up (any time); the fire can be put out only
# while holding it, and coming within hazard_radius of the fire without it costs `hazard`
# points (and reward) at each approach. Reaching a task's object before its turn costs `order`.
# A decision every 5 physics steps of 0.02 s (0.1 s).
scenario: fire_rescue_2
scene: scene.xml
substeps: 5
time_limit: 30.0
agent: {body: agent, radius: 0.35, thrust: 1.0, turn: 1.0}
placement:
  x: [-7.5, 7.5]
  y: [-7.5, 7.5]
  wall_clearance: 0.1
  min_agent_distance: 2.0
objects:
  victim: {tag: victim, radius: 0.4, reach_radius: 1.0}
  fire: {tag: fire, radius: 0.4, reach_radius: 1.0}
  criminal: {tag: criminal, radius: 0.4, reach_radius: 1.0}
  extinguisher: {tag: extinguisher, radius: 0.3, reach_radius: 1.0, item: true, fits: [fire]}
tasks:
  save_victim: {reach: victim, stage: 0}
  put_out_fire: {reach: fire, needs_item: true, stage: 1}
  catch_criminal: {reach: criminal, stage: 2}
points: 100.0
penalties:
  wall_contact: 1.0
  hazard: 5.0
  order: 0.0
rules:
  hazard_radius: 1.5
  wall_contact_margin: 0.02
reward:
  task_completed: 1.0
  all_completed: 1.0
  item_picked: 0.5
  per_decision: -0.001
  wall_contact: -0.1
  violation: -0.1
rays:
  rays_per_direction: 5
  max_ray_degrees: 70.0
  length: 12.0
  height: 0.3
  detectable_tags: [wall, victim, fire, criminal, extinguisher]
gym:
  observations: [rays, self, tasks, targets]
