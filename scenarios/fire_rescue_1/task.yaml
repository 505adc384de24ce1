# Experiment 1 of the MDRL-BT paper (section 5.1): save the victim, put out the fire and catch
# the criminal, each by reaching it, in any order, as fast as possible.
# A decision every 5 physics steps of 0.02 s (0.1 s), as ML-Agents' DecisionRequester with
# DecisionPeriod 5 at Unity's default fixed timestep.
scenario: fire_rescue_1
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
tasks:
  save_victim: {reach: victim}
  put_out_fire: {reach: fire}
  catch_criminal: {reach: criminal}
points: 100.0
penalties:
  wall_contact: 1.0
rules:
  wall_contact_margin: 0.02
reward:
  task_completed: 1.0
  all_completed: 1.0
  per_decision: -0.001
  wall_contact: -0.1
rays:
  rays_per_direction: 5
  max_ray_degrees: 70.0
  length: 12.0
  height: 0.3
  detectable_tags: [wall, victim, fire, criminal]
gym:
  observations: [rays, self, tasks, targets]
