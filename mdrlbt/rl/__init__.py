"""Learning algorithms: PPO, SAC (continuous and discrete), curiosity (ICM) and RND.

The API is four calls, the same for every algorithm, so any driver can feed a brain: a
gymnasium vector env (``driver.train``), or behavior-tree learning nodes that ask for decisions
at irregular times::

    learner = make_learner(settings, obs_size, ActionSpace(discrete=True, size=4))
    decision = learner.act(obs[B, D], mask[B, A] | None, deterministic=False)
    #   one batched forward pass for all pending requests of a control step;
    #   decision.actions [B] (int) or [B, A] (float in [-1, 1]), decision.log_probs [B]
    learner.record(Transitions(slots, obs, actions, rewards, steps, terminated, truncated,
                               next_obs, log_probs, masks, next_masks))
    #   finished transitions, any subset of slots: a slot (copy x node) owns one trajectory;
    #   ``steps`` = k control steps the transition spanned (SMDP: discounted by gamma**k,
    #   the reward is what the driver accumulated over those k steps)
    if learner.ready():
        stats = learner.update()   # raises TrainingDiverged on a NaN/inf loss
    state = learner_state(learner, with_buffer=True)   # tensors and plain containers
    load_learner_state(learner, state, path, "brain")   # CheckpointError if it does not fit

Several nodes share a brain by using one learner with distinct slot ids. ``terminated`` means
the option/episode really ended (no bootstrap); ``truncated`` means it was cut (time limit):
its value is bootstrapped from ``next_obs``. Masks: True = allowed; masked actions are never
chosen, and discrete SAC excludes them from its expectations and its target entropy.

Reward signals (``reward_signals`` of the brain settings): with PPO every signal (extrinsic,
curiosity, rnd) has its own value head and its own gamma, and the advantages are summed, as
ML-Agents does; intrinsic signals are non-episodic. With SAC intrinsic rewards are added to the
extrinsic reward, weighted by their strength, under the extrinsic gamma.

Speed on small CPUs: PPO acts through a numpy mirror of its policy network (views sharing
memory with the torch parameters, ~10x cheaper than a torch forward at acting batch sizes),
buffers are preallocated numpy arrays filled a batch at a time, twin critics and PPO's
policy/value pair run as one batched matmul per layer, optimizers are fused Adam. Building a
learner pins torch to one thread (``threads.LEARNER_THREADS``): results then do not depend on
the thread settings, and one thread is as fast below batches of ~64 (NOTES-mujoco-torch.md).

Modules: ``algorithms`` (``make_learner``: the algorithm a brain's settings ask for);
``ppo``, ``sac``, ``sac_discrete`` (the algorithms); ``off_policy`` (what both SACs share);
``reward_signals`` (ICM, RND); ``networks``, ``buffers``, ``normalizers``, ``sampling``,
``schedules``, ``learner_state`` (shared parts); ``transitions`` (the data passed in and out);
``driver`` (gymnasium vector envs); ``gridworld`` (a sparse-reward task); ``config`` (settings,
imports no torch). Importing this package imports nothing heavy; import the modules.
"""
