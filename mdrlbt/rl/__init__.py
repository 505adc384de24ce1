"""Learning algorithms: PPO, SAC (continuous and discrete), curiosity (ICM) and RND."""
