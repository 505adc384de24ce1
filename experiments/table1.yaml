# The MDRL-BT paper's Table 1 (section 5.2), reproduced by `mdrlbt experiment`:
#
#   mdrlbt experiment experiments/table1.yaml [--budget-scale F] [--episodes N]
#                     [--only ROW ...] [--out DIR]
#
# Every row is trained (rows without learning nodes are only evaluated), then evaluated over
# `episodes` episodes; the table is printed beside the paper's values and written to DIR
# (default runs/table1) as table1.md, table1.csv and table1.json, with figures/ (training
# curves per experiment: the paper's Figure 8; score and time distributions: Figure 9).
# Finished rows are kept: running the command again resumes where it stopped.
#
# Budgets. The paper trained 10^6 to 10^8 steps per row on a GPU machine. These budgets are
# for a 2-core CPU machine and keep the paper's ratios only roughly (the option models train
# for less, as in the paper; experiments 2 and 3 get more). Measured here: PPO rows train at
# about 8,000 control steps per second, SAC rows at about 1,000-1,500, and evaluating 32000
# episodes takes 1.5-9 minutes a row (longer while no episode finishes early), so with
# --episodes 32000 evaluation dominates: the whole table takes about two hours. Scale every
# budget with --budget-scale.
mdrlbt_experiment: 1
name: MDRL-BT Table 1
defaults:
  episodes: 1000        # the paper: 32000
  seed: 0               # training seed
  eval_seed: 1          # evaluation placements differ from training's
  n_envs: 16            # copies trained together
  eval_envs: 256        # copies evaluated together
rows:
  # ---- experiment 1: fire_rescue_1 (victim, fire, criminal in any order)
  - {id: exp1_bt, experiment: 1, model: BT, tree: ../trees/exp1_bt.yaml,
     paper: {score: 92.4365, time: 13.2821}}
  - {id: exp1_ppo, experiment: 1, model: PPO, tree: ../trees/exp1_ppo.yaml, steps: 300000,
     paper: {score: 96.5761, time: 9.0265, steps: 1.0e7}}
  - {id: exp1_sac, experiment: 1, model: SAC, tree: ../trees/exp1_sac.yaml, steps: 200000,
     paper: {score: 95.4983, time: 13.1198, steps: 1.0e7}}
  - {id: exp1_bt_ppo, experiment: 1, model: BT_ppo, tree: ../trees/exp1_bt_ppo.yaml,
     steps: 300000, paper: {score: 96.5513, time: 9.5955, steps: 1.0e7}}
  - {id: exp1_bt_sac, experiment: 1, model: BT_sac, tree: ../trees/exp1_bt_sac.yaml,
     steps: 200000, paper: {score: 96.1467, time: 11.2166, steps: 1.0e7}}
  - {id: exp1_option_ppo, experiment: 1, model: Option_ppo,
     tree: ../trees/exp1_option_ppo.yaml, steps: 250000,
     paper: {score: 97.4605, time: 8.8977, steps: 5.0e6}}
  - {id: exp1_option_sac, experiment: 1, model: Option_sac,
     tree: ../trees/exp1_option_sac.yaml, steps: 200000,
     paper: {score: 97.7533, time: 8.5394, steps: 3.0e6}}
  - {id: exp1_option_pre, experiment: 1, model: Option_pre,
     tree: ../trees/exp1_option_pre.yaml, steps: 60000,
     init_from: {navigator: exp1_bt_ppo},     # the pre-trained, frozen action nodes
     paper: {score: 97.7208, time: 8.2931, steps: 1.0e6}}
  # ---- experiment 2: fire_rescue_2 (extinguisher first, tasks in stage order)
  - {id: exp2_bt, experiment: 2, model: BT, tree: ../trees/exp2_bt.yaml}   # not in Table 1
  - {id: exp2_ppo, experiment: 2, model: PPO, tree: ../trees/exp2_ppo.yaml, steps: 400000,
     paper: {score: 71.2845, time: 12.2972, steps: 3.0e7}}
  - {id: exp2_sac, experiment: 2, model: SAC, tree: ../trees/exp2_sac.yaml, steps: 250000,
     paper: {score: 84.8081, time: 17.5410, steps: 3.0e7}}
  - {id: exp2_bt_ppo, experiment: 2, model: BT_ppo, tree: ../trees/exp2_bt_ppo.yaml,
     steps: 400000, paper: {score: 94.2582, time: 12.3749, steps: 3.0e7}}
  # ---- experiment 3: fire_rescue_3 (absent objects, fitting extinguishers, criminal, door)
  - {id: exp3_bt, experiment: 3, model: BT, tree: ../trees/exp3_bt.yaml}   # not in Table 1
  - {id: exp3_ppo, experiment: 3, model: PPO (other), tree: ../trees/exp3_ppo.yaml,
     steps: 400000, paper: {steps: 1.0e8}}
  - {id: exp3_sac, experiment: 3, model: SAC (other), tree: ../trees/exp3_sac.yaml,
     steps: 250000, paper: {steps: 1.0e8}}
  - {id: exp3_mixed, experiment: 3, model: mixed, tree: ../trees/exp3_mixed.yaml,
     steps: 500000, paper: {score: 90.2595, time: 19.5666, steps: 1.0e8}}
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
  - text: BT_ppo beats flat PPO and SAC in experiment 2
    kind: beats
    rows: [exp2_bt_ppo]
    others: [exp2_ppo, exp2_sac]
  - text: only the mixed model scores positive in experiment 3
    kind: only_positive
    rows: [exp3_mixed]
    others: [exp3_ppo, exp3_sac]
  - text: curiosity helps on coins_2d
    kind: beats
    rows: [coins_bt_ppo_curiosity]
    others: [coins_bt_ppo]
