"""The simulated world: MuJoCo scenes (MJCF) and their task files, stepped as one
``mujoco.batch.Batch`` with random placement, ray sensors, task rules and scoring, the
scenario nodes that read and act on a copy of it, and scripted navigation. It owns the
scenario files too: the catalogue of built-in and custom scenarios (``scenario_catalog``),
the task file's schema and its checks (``task_config``, ``task_loader``, each problem at
file:line:col) and the text checks of a scene (``scene_file``), none of which loads MuJoCo;
the checks of a tree against its scenario are the compiler's (``scenario_checks``).
"""
