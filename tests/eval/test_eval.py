"""``mdrlbt eval``: the hand-written baseline's score, exact counts, determinism, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from mdrlbt.cli.eval_render import register
from mdrlbt.cli.limits import EPISODES_MAX
from mdrlbt.evaluation import evaluate, prepare

TREES = Path(__file__).resolve().parents[2] / "trees"
EXP1 = str(TREES / "exp1_bt.yaml")
JSON_KEYS = {
    "tree", "scenario", "episodes", "envs", "seed",
    "score_mean", "score_std", "score_min", "score_max",
    "time_mean", "time_std", "time_min", "time_max",
    "completion_rate", "wall_contacts_mean", "violations_mean",
    "score_ci95", "time_ci95", "stochastic", "first_episode",
}  # fmt: skip


@pytest.fixture(scope="module")
def cli() -> typer.Typer:
    app = typer.Typer(pretty_exceptions_enable=False)
    app.callback()(lambda: None)
    register(app)
    return app


def run_cli(app: typer.Typer, *args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_the_hand_written_bt_scores_at_least_90_on_experiment_1() -> None:
    summary, log = evaluate(EXP1, 1000, seed=0, envs=200)
    print(summary)
    assert summary.episodes == len(log.scores) == 1000
    assert summary.score_mean >= 90.0
    assert summary.completion_rate >= 0.95
    assert summary.time_mean < 20.0


@pytest.mark.parametrize(("episodes", "envs", "copies"), [(37, 8, 8), (3, 8, 3), (16, 16, 16)])
def test_episodes_are_counted_exactly(episodes: int, envs: int, copies: int) -> None:
    summary, log = evaluate(EXP1, episodes, seed=1, envs=envs)
    assert (summary.episodes, summary.envs, len(log.times)) == (episodes, copies, episodes)


def test_every_episode_is_played_once_and_copies_stop_when_none_is_left() -> None:
    run = prepare(EXP1, 4, seed=2)
    started: list[int] = []
    reset = run.world.reset

    def recording_reset(mask=None, first_episode=None) -> None:  # noqa: ANN001
        reset(mask, first_episode)
        rows = np.arange(4) if mask is None else np.asarray(mask)
        started.extend(run.world.episode[rows].tolist())

    run.world.reset = recording_reset
    run.loop.run(10, first_episode=5)
    assert sorted(started) == list(range(5, 15))
    assert not run.loop.counting.any()


def test_same_seed_and_copies_give_identical_json(cli: typer.Typer) -> None:
    args = ("eval", EXP1, "--episodes", "24", "--envs", "6", "--seed", "5", "--json")
    first, second = run_cli(cli, *args), run_cli(cli, *args)
    assert first[0] == 0 and first[1] == second[1]
    assert set(json.loads(first[1])) == JSON_KEYS
    other = run_cli(cli, "eval", EXP1, "--episodes", "24", "--envs", "6", "--seed", "6", "--json")
    assert other[1] != first[1]


@pytest.mark.parametrize("flag", [[], ["--stochastic"]])
def test_eval_prints_the_95_percent_interval_of_the_mean(cli: typer.Typer, flag: list) -> None:
    args = ("eval", EXP1, "--episodes", "12", "--envs", "4", "--seed", "2")
    code, out, _ = run_cli(cli, *args, "--json", *flag)
    summary = json.loads(out)
    _, log = evaluate(EXP1, 12, seed=2, envs=4)
    for name, values in (("score", log.scores), ("time", log.times)):
        half = 2.2009852 * values.std(ddof=1) / np.sqrt(12)  # Student's t(0.975, 11)
        low, high = summary[f"{name}_ci95"]
        assert low == pytest.approx(values.mean() - half, abs=1e-6)
        assert high == pytest.approx(values.mean() + half, abs=1e-6)
    assert summary["stochastic"] is bool(flag)
    code, table, _ = run_cli(cli, *args, *flag)
    assert code == 0
    low, high = summary["time_ci95"]
    line = next(line for line in table.splitlines() if "time (s)" in line)
    assert f"{summary['time_mean']:.2f} ± {summary['time_std']:.2f}" in line
    assert f"[{low:.2f}, {high:.2f}]" in line
    assert ("sampled actions" if flag else "(greedy)") in table


def test_one_episode_has_no_interval(cli: typer.Typer) -> None:
    code, out, _ = run_cli(cli, "eval", EXP1, "--episodes", "1", "--json")
    assert (code, json.loads(out)["score_ci95"], json.loads(out)["time_ci95"]) == (0, None, None)


@pytest.mark.parametrize(("df", "quantile"), [
    (1, 12.7062047), (5, 2.5705818), (11, 2.2009852), (30, 2.0422725), (31, 2.0395134),
    (60, 2.0002978), (120, 1.9799304),
])  # fmt: skip
def test_t_quantiles_match_the_tables(df: int, quantile: float) -> None:
    from mdrlbt.intervals import t_975

    assert t_975(df) == pytest.approx(quantile, abs=1e-6)


def test_plot_writes_a_png(cli: typer.Typer, tmp_path: Path) -> None:
    out = tmp_path / "eval.png"
    code, stdout, _ = run_cli(
        cli, "eval", EXP1, "--episodes", "8", "--envs", "8", "--plot", str(out)
    )
    assert code == 0 and "score" in stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _tree(tmp_path: Path, text: str) -> str:
    path = tmp_path / "tree.yaml"
    path.write_text(text, encoding="utf-8")
    return str(path)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            None,
            "{path}:1:1: error: file not found (check the path)",
        ),
        (
            "mdrlbt: 1\nscenario: fire_rescue_1\nroot:\n  MoveTo: {object: vctim}\n",
            "{path}:4:12: error: MoveTo: object 'vctim' is not in scenario fire_rescue_1 "
            "(did you mean 'victim'? valid: criminal, fire, victim)",
        ),
        (
            "mdrlbt: 1\nroot:\n  MoveTo: {object: victim}\n",
            "{path}:1:1: error: the tree names no scenario to run in (add 'scenario: NAME' at "
            "the top (valid: coins_2d, fire_rescue_1, fire_rescue_2, fire_rescue_3))",
        ),
        (
            "mdrlbt: 1\nscenario: fire_rescue_9\nroot:\n  MoveTo: {object: victim}\n",
            "{path}:2:11: error: unknown scenario 'fire_rescue_9' (did you mean "
            "'fire_rescue_3'? valid: coins_2d, fire_rescue_1, fire_rescue_2, fire_rescue_3)",
        ),
    ],
)
def test_bad_input_gives_diagnostics_and_exit_2(
    cli: typer.Typer, tmp_path: Path, text: str | None, expected: str
) -> None:
    path = str(tmp_path / "missing.yaml") if text is None else _tree(tmp_path, text)
    code, stdout, stderr = run_cli(cli, "eval", path, "--episodes", "2")
    assert (code, stdout) == (2, "")
    assert stderr.splitlines() == [expected.format(path=path)]


def test_more_episodes_than_an_evaluation_keeps_is_a_usage_error(cli: typer.Typer) -> None:
    code, stdout, stderr = run_cli(cli, "eval", EXP1, "--episodes", str(EPISODES_MAX + 1))
    assert (code, stdout) == (2, "")
    inside = [line.strip("│ ").rstrip() for line in stderr.splitlines() if line.startswith("│")]
    assert " ".join(inside) == (
        f"Invalid value for '--episodes': Input should be less than or equal to {EPISODES_MAX}"
    )


def test_a_tree_the_compiler_rejects_gives_its_diagnostics(
    cli: typer.Typer, tmp_path: Path
) -> None:
    path = _tree(tmp_path, "mdrlbt: 1\nscenario: fire_rescue_1\nroot:\n  MoveTox: {object: a}\n")
    code, stdout, stderr = run_cli(cli, "eval", path)
    assert (code, stdout) == (2, "")
    assert stderr.startswith(f"{path}:4:3: error: ")
    assert "Traceback" not in stderr


LEARNING_TREE = """mdrlbt: 1
scenario: fire_rescue_1
brains:
  navigator: {algorithm: ppo, observations: [rays, target, self], actions: move4}
root:
  Sequence:
    children:
      - MoveTo: {object: victim}
      - Learn: {brain: navigator, goal: reach, target: fire}
"""


def test_an_untrained_learning_tree_is_refused(cli: typer.Typer, tmp_path: Path) -> None:
    path = _tree(tmp_path, LEARNING_TREE)
    for command in ("eval", "render"):
        code, stdout, stderr = run_cli(cli, command, path)
        assert (code, stdout) == (2, "")
        assert stderr.splitlines() == [
            f"{path}:9:9: error: Learn is a learning node: an untrained tree cannot be "
            "evaluated (train it with 'mdrlbt train' and evaluate its run directory (runs/NAME))"
        ]
