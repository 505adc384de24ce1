# The paper's 2D corgi game (section 5.2, "2D"), as a top-down task: collect the four coins
# lying in the corners of the arena within the time limit. Sparse reward: 1 per coin and
# nothing else (the paper adds curiosity to this one).
# A decision every 5 physics steps of 0.02 s (0.1 s).
scenario: coins_2d
scene: scene.xml
substeps: 5
time_limit: 20.0
agent: {body: agent, radius: 0.35, thrust: 1.0, turn: 1.0}
placement:
  x: [-5.5, 5.5]
  y: [-5.5, 5.5]
  wall_clearance: 0.1
  min_agent_distance: 2.0
objects:
  coin_ne: {tag: coin, radius: 0.3, reach_radius: 0.8, placement: fixed}
  coin_nw: {tag: coin, radius: 0.3, reach_radius: 0.8, placement: fixed}
  coin_se: {tag: coin, radius: 0.3, reach_radius: 0.8, placement: fixed}
  coin_sw: {tag: coin, radius: 0.3, reach_radius: 0.8, placement: fixed}
tasks:
  collect_ne: {reach: coin_ne}
  collect_nw: {reach: coin_nw}
  collect_se: {reach: coin_se}
  collect_sw: {reach: coin_sw}
points: 100.0
penalties:
  wall_contact: 0.0
reward:
  task_completed: 1.0
  all_completed: 0.0
  per_decision: 0.0
  wall_contact: 0.0
rays:
  rays_per_direction: 4
  max_ray_degrees: 60.0
  length: 10.0
  height: 0.3
  detectable_tags: [wall, coin]
gym:
  observations: [rays, self, tasks]
