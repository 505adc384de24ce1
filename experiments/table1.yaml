# The MDRL-BT paper's Table 1 (section 5.2), reproduced by `mdrlbt experiment`:
#
#   mdrlbt experiment experiments/table1.yaml [--budget-scale F] [--episodes N]
#                     [--only ROW ...] [--out DIR]
#
# Every row that learns is trained once per seed (`seeds:`), then every row is evaluated on
# `episodes` episodes split over its seeds (seed k of 3 plays the k-th third), greedy and with
# sampled actions. Every row plays the same placements (one `eval_seed`; episode i is the same
# placement in every row), so rows are compared episode by episode. The table shows the mean
# over seeds ± the spread across seeds beside the paper's values; a claim holds only when
# its differences are above zero beyond their 95 % intervals (a stratified bootstrap over
# seeds and the paired episodes within them). It is written to DIR (default runs/table1) as
# table1.md, table1.csv and table1.json, with figures/ (training curves per experiment: the
# paper's Figure 8; score and time distributions: Figure 9). Finished (row, seed) pairs are
# kept, and an interrupted training resumes from its last checkpoint: running the command
# again goes on where it stopped.
#
# Budgets: at most 1/10 of the paper's steps per row, in the paper's ratios between the rows a
# claim compares (exp1: 1e6 for the flat and sequence rows, 5e5 Option_ppo, 3e5 Option_sac,
# 1e5 of planner training for Option_pre on BT_ppo's frozen navigator; exp2 3e6; exp3 1e7).
# Measured on this 2-core machine before: PPO rows train at 8,000-20,000 control steps per
# second, SAC rows far slower, and evaluating 32000 episodes takes 1.5-15 minutes a row and
# mode. Scale every budget with --budget-scale.
mdrlbt_experiment: 1
name: MDRL-BT Table 1
defaults:
  episodes: 32000       # as the paper: split over each row's seeds
  seeds: [0, 1, 2]      # training seeds of every row that learns
  eval_seed: 1          # evaluation placements differ from training's (seeds 0-2)
  n_envs: 32            # copies trained together, as `mdrlbt train`
  eval_envs: 256        # copies evaluated together
rows:
  # ---- experiment 1: fire_rescue_1 (victim, fire, criminal in any order)
  - {id: exp1_bt, experiment: 1, model: BT, tree: ../trees/exp1_bt.yaml,
     paper: {score: 92.4365, time: 13.2821}}
  - {id: exp1_ppo, experiment: 1, model: PPO, tree: ../trees/exp1_ppo.yaml, steps: 1000000,
     paper: {score: 96.5761, time: 9.0265, steps: 1.0e7}}
  - {id: exp1_sac, experiment: 1, model: SAC, tree: ../trees/exp1_sac.yaml, steps: 1000000,
     paper: {score: 95.4983, time: 13.1198, steps: 1.0e7}}
  - {id: exp1_bt_ppo, experiment: 1, model: BT_ppo, tree: ../trees/exp1_bt_ppo.yaml,
     steps: 1000000, paper: {score: 96.5513, time: 9.5955, steps: 1.0e7}}
  - {id: exp1_bt_sac, experiment: 1, model: BT_sac, tree: ../trees/exp1_bt_sac.yaml,
     steps: 1000000, paper: {score: 96.1467, time: 11.2166, steps: 1.0e7}}
  - {id: exp1_option_ppo, experiment: 1, model: Option_ppo,
     tree: ../trees/exp1_option_ppo.yaml, steps: 500000,
     paper: {score: 97.4605, time: 8.8977, steps: 5.0e6}}
  - {id: exp1_option_sac, experiment: 1, model: Option_sac,
     tree: ../trees/exp1_option_sac.yaml, steps: 300000,
     paper: {score: 97.7533, time: 8.5394, steps: 3.0e6}}
  - {id: exp1_option_pre, experiment: 1, model: Option_pre,
     tree: ../trees/exp1_option_pre.yaml, steps: 100000,
     init_from: {navigator: exp1_bt_ppo},     # the pre-trained, frozen action nodes
     paper: {score: 97.7208, time: 8.2931, steps: 1.0e6}}
  # the scripted planner of Option_pre's gain: nearest task first (SetNearest), with the same
  # frozen navigator (seed k: BT_ppo's seed k), so its time differs from BT_ppo's and from
  # Option_pre's only by the order the tasks are visited in; not in the paper
  - {id: exp1_bt_nearest, experiment: 1, model: BT_ppo nearest-first,
     tree: ../trees/exp1_bt_nearest.yaml, init_from: {navigator: exp1_bt_ppo}}
  # ---- experiment 2: fire_rescue_2 (extinguisher first, tasks in stage order)
  - {id: exp2_bt, experiment: 2, model: BT, tree: ../trees/exp2_bt.yaml}   # not in Table 1
  - {id: exp2_ppo, experiment: 2, model: PPO, tree: ../trees/exp2_ppo.yaml, steps: 3000000,
     paper: {score: 71.2845, time: 12.2972, steps: 3.0e7}}
  - {id: exp2_sac, experiment: 2, model: SAC, tree: ../trees/exp2_sac.yaml, steps: 3000000,
     paper: {score: 84.8081, time: 17.5410, steps: 3.0e7}}
  - {id: exp2_bt_ppo, experiment: 2, model: BT_ppo, tree: ../trees/exp2_bt_ppo.yaml,
     steps: 3000000, paper: {score: 94.2582, time: 12.3749, steps: 3.0e7}}
  # ---- experiment 3: fire_rescue_3 (absent objects, fitting extinguishers, criminal, door)
  - {id: exp3_bt, experiment: 3, model: BT, tree: ../trees/exp3_bt.yaml}   # not in Table 1
  - {id: exp3_ppo, experiment: 3, model: PPO (other), tree: ../trees/exp3_ppo.yaml,
     steps: 10000000, paper: {steps: 1.0e8}}
  - {id: exp3_sac, experiment: 3, model: SAC (other), tree: ../trees/exp3_sac.yaml,
     steps: 10000000, paper: {steps: 1.0e8}}
  # the mixed tree with its three SAC options replaced by the composites they reorder: the
  # paper's "simple model of BT_ppo", one of its "other" rows
  - {id: exp3_bt_ppo, experiment: 3, model: BT_ppo (other), tree: ../trees/exp3_bt_ppo.yaml,
     steps: 10000000, paper: {steps: 1.0e8}}
  - {id: exp3_mixed, experiment: 3, model: mixed, tree: ../trees/exp3_mixed.yaml,
     steps: 10000000, paper: {score: 90.2595, time: 19.5666, steps: 1.0e8}}
  # ---- the 2D game (section 5.2, "2D"; Figure 8f, no Table 1 entry)
  - {id: coins_bt_ppo, experiment: coins_2d, model: BT_ppo, tree: ../trees/coins_bt_ppo.yaml,
     steps: 150000}
  - {id: coins_bt_ppo_curiosity, experiment: coins_2d, model: BT_ppo + curiosity,
     tree: ../trees/coins_bt_ppo_curiosity.yaml, steps: 150000}
claims:
  - text: option models beat sequence models in experiment 1
    kind: beats
    rows: [exp1_option_ppo, exp1_option_sac, exp1_option_pre]
    others: [exp1_bt_ppo, exp1_bt_sac]
  - text: Option_pre takes less time than BT_ppo on the same placements
    kind: faster
    rows: [exp1_option_pre]
    others: [exp1_bt_ppo]
  # both gains are measured against BT_ppo with the same navigator, so "Option_pre gains at
  # least the nearest-first row's gain" is "Option_pre is at least as fast as nearest-first"
  - text: Option_pre gains at least the nearest-first row's time over BT_ppo
    kind: faster
    rows: [exp1_option_pre]
    others: [exp1_bt_nearest]
  - text: BT_ppo beats flat PPO and SAC in experiment 2
    kind: beats
    rows: [exp2_bt_ppo]
    others: [exp2_ppo, exp2_sac]
  - text: only the mixed model scores positive in experiment 3
    kind: only_positive
    rows: [exp3_mixed]
    others: [exp3_ppo, exp3_sac, exp3_bt_ppo]
  - text: curiosity helps on coins_2d
    kind: beats
    rows: [coins_bt_ppo_curiosity]
    others: [coins_bt_ppo]
