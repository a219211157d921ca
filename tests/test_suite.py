"""The suite's potentials at hand-computed states, and each task composes from its YAML (issue 16)."""

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pba_bench.suite import acrobot, cartpole, frozen_lake_8x8, mountain_car_v0


def test_mountain_car_energy_by_hand():
    e_goal = 0.0025 / 3 * (math.sin(1.5) + 1)
    assert mountain_car_v0.energy(np.array([-math.pi / 6, 0.0]), {}) == pytest.approx(-0.0025 / 3 / e_goal)
    assert mountain_car_v0.energy(np.array([0.5, 0.0]), {}) == pytest.approx(0.0025 / 3 * math.sin(1.5) / e_goal)
    assert mountain_car_v0.energy(np.array([0.0, 0.05]), {}) == pytest.approx(0.5 * 0.05 ** 2 / e_goal)


@pytest.mark.parametrize("v, action, expected", [(0.01, 2, 1.0), (0.01, 0, 0.0), (-0.01, 0, 1.0), (-0.01, 2, 0.0),
                                                 (0.01, 1, 0.0), (0.0, 0, 1.0), (0.0, 2, 1.0), (0.0, 1, 0.0)])
def test_mountain_car_push_along_velocity(v, action, expected):
    assert mountain_car_v0.push_along_velocity(np.array([-0.5, v]), action, {}) == expected


def test_acrobot_potentials_by_hand():
    hanging = np.array([1.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # both links straight down
    assert acrobot.tip_height(hanging, {}) == -2.0
    up = np.array([-1.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # first link up, second in line with it
    assert acrobot.tip_height(up, {}) == 2.0
    swinging = np.array([1.0, 0.0, 1.0, 0.0, 0.0, 0.7])
    assert [acrobot.torque_along_swing(swinging, a, {}) for a in (0, 1, 2)] == [0.0, 0.0, 1.0]
    swinging[5] = -0.7
    assert [acrobot.torque_along_swing(swinging, a, {}) for a in (0, 1, 2)] == [1.0, 0.0, 0.0]


def test_cartpole_potentials_by_hand():
    assert cartpole.upright(np.array([0.0, 0.0, 0.0, 0.0]), {}) == 1.0
    assert cartpole.upright(np.array([0.0, 0.0, -0.2095, 0.0]), {}) == pytest.approx(0.0)
    leaning_right = np.array([0.0, 0.0, 0.05, 0.0])
    assert (cartpole.push_under_the_lean(leaning_right, 1, {}), cartpole.push_under_the_lean(leaning_right, 0, {})) == (1.0, 0.0)


def test_frozen_lake_8x8_distance_by_hand():
    assert frozen_lake_8x8.closer_to_goal_8x8(0, {}) == -1.0
    assert frozen_lake_8x8.closer_to_goal_8x8(63, {}) == 0.0
    assert frozen_lake_8x8.closer_to_goal_8x8(7, {}) == pytest.approx(-0.5)  # top-right: 7 rows from the goal
    assert [frozen_lake_8x8.toward_goal(0, a, {}) for a in range(4)] == [0.0, 1.0, 1.0, 0.0]
    assert frozen_lake_8x8.toward_goal(63, 2, {}) == 0.0


@pytest.mark.parametrize("task, scheme", [("mountain_car_v0", "back"), ("acrobot", "ahead"), ("cartpole", "back"),
                                          ("frozen_lake_8x8", "pbrs"), ("frozen_lake_8x8", "back")])
def test_each_task_composes_with_its_potentials_and_passes_the_checks(task, scheme):
    from composing import compose

    from pba_bench import build

    algo = "ac_tabular" if task == "frozen_lake_8x8" else "ac_nn"
    env, built, _ = build.check(compose([f"env={task}", f"algo={algo}", f"scheme={scheme}"]))
    assert env.name == "gym" and built.potential is not None


# --- every suite task x every algo it supports, on a tiny budget ---------------------------------

def _tasks():
    """Every conf/env preset that is not a registered env itself: the suite's tasks and the advice
    experiments' (a new one is picked up here by its YAML alone)."""
    from pathlib import Path

    from pba_bench import cli
    from pba_bench.envs import registry

    return sorted(p.stem for p in Path(cli.config_dir(), "env").glob("*.yaml") if p.stem not in registry.ENVS)


def _algos(task):
    from composing import compose

    from composing import algo_overrides

    from pba_bench import build
    from pba_bench.errors import ConfigError
    from pba_bench.trainers import registry as algos

    out = []
    for algo in algos.ALGOS:
        try:
            build.check_spaces(algo, build.to_objects(compose([f"env={task}", *algo_overrides(algo)]))[0])
            out.append(algo)
        except ConfigError:
            pass
    return out


CASES = [(task, algo) for task in _tasks() for algo in _algos(task)]


def test_the_presets_hold_the_suites_four_tasks_and_frozen_lake_runs_the_tabular_learners():
    # the suite's four tasks and the advice experiments' two (scripts/advice.sh)
    assert _tasks() == ["acrobot", "advice_grid", "advice_toy", "cartpole", "frozen_lake_8x8", "mountain_car_v0"]
    assert {"ac_tabular", "soft_q"} <= set(_algos("frozen_lake_8x8"))


@pytest.mark.parametrize("task, algo", CASES)
def test_each_task_trains_each_algo_it_supports_with_evaluation(tmp_path, task, algo):
    from composing import compose

    from composing import algo_overrides, scheme_overrides

    from pba_bench import files, runner
    from pba_bench.trainers import registry as algos

    if algo.startswith("sb3_"):
        pytest.importorskip("stable_baselines3")
    schemes = [s for s in algos.spec(algo).schemes if algo != "external" or s != "ahead"]  # reinforce: no ahead
    evaluated = algo != "external"  # pba-bench cannot play a user's policy
    plan = ["eval_every=1", "eval_episodes=2"] if evaluated else []
    for scheme in (schemes[-1], "none"):  # the richest scheme it takes, and the baseline
        summary = runner.run(compose([f"env={task}", *algo_overrides(algo), *scheme_overrides(scheme), "episodes=2",
                                      "env.max_episode_steps=12", *plan]), tmp_path / scheme)
        assert summary["episodes"] == 2 and summary.get("eval_points", 0) == (2 if evaluated else 0)
        assert (tmp_path / scheme / files.EVAL).is_file() == evaluated


# --- FrozenLake 8x8: PBRS leaves the optimal policy alone, exactly ----------------------------

def test_frozen_lake_pbrs_shifts_q_star_by_the_potential_exactly():
    """Ng et al.'s invariance on the known model: Q*' = Q* - phi(s) for R' = R + gamma phi(s') - phi(s)
    with phi = 0 at terminal states, so the greedy policy is the same."""
    from pba_bench.envs import gym_env, tabular
    from pba_bench.envs.gym_env import GymConfig

    model = tabular.exact_model(gym_env.tabular_model(GymConfig(id="FrozenLake-v1", kwargs={"map_name": "8x8"})))
    gamma = 0.99
    live = np.ones(model.P.shape[0], dtype=bool)
    live[list(model.terminal)] = False
    phi = np.where(live, [frozen_lake_8x8.closer_to_goal_8x8(s, {}) for s in range(64)], 0.0)
    shaped = model.R + gamma * model.P @ phi - phi[:, None]

    def q_star(R):
        V = np.zeros(64)
        for _ in range(5000):
            Q = R + gamma * model.P @ V
            V = np.where(live, Q.max(axis=1), 0.0)
        return Q

    Q, Q_shaped = q_star(model.R), q_star(shaped)
    assert np.abs((Q_shaped + phi[:, None] - Q)[live]).max() < 1e-10
    def optimal_actions(q):  # actions within rounding of the best (some states have ties)
        return q >= q.max(axis=1, keepdims=True) - 1e-9

    assert np.array_equal(optimal_actions(Q_shaped[live]), optimal_actions(Q[live]))


# --- the suite's table, by hand -----------------------------------------------------------------

def test_first_quarter_return_and_env_steps_to_threshold_by_hand():
    import pandas as pd

    from pba_bench.report import suite

    curve = pd.DataFrame({"env_return": [1.0, 3.0, 5.0, 7.0, 9.0, 11.0, 13.0, 15.0], "length": [10, 20, 30, 40, 50, 60, 70, 80]})
    assert suite.first_part_return(curve) == 2.0  # the first 2 of 8 episodes
    assert suite.env_steps_to_converge(curve, 3) == 60.0
    assert suite.env_steps_to_converge(curve, None) == math.inf
    # several envs stepped together: the summary's count, not the lengths (which miss the other envs')
    assert suite.env_steps_to_converge(curve, 3, n_envs=4, recorded=128.0) == 128.0
    assert math.isnan(suite.env_steps_to_converge(curve, 3, n_envs=4))


def test_the_table_by_hand():
    import pandas as pd
    from scipy import stats as sps

    from pba_bench.report import stats, suite

    rows = []
    for scheme, first, conv in (("none", [0.0, 1.0, 2.0], [False, False, True]), ("pbrs", [5.0, 6.0, 7.0], [True] * 3),
                                ("back", [0.5, 1.5, 2.5], [False, True, True])):
        for seed, (f, c) in enumerate(zip(first, conv)):
            rows.append({"env.id": "X-v0", "algo.name": "ac_nn", "scheme.name": scheme, "seed": seed, "converged": c,
                         "episodes_to_converge": 4 if c else None, "env_steps": 100, "episodes": 8,
                         "first_part_return": f, "env_steps_to_converge": 40.0 * (seed + 1) if c else math.inf,
                         "final_eval_return": f + 1, "converge_threshold": 1.0})
    out = suite.table(pd.DataFrame(rows)).set_index("scheme")
    assert list(out.index) == ["none", "pbrs", "back"]
    assert out.loc["back", "converged_pct"] == pytest.approx(200 / 3)
    low, high = stats.wilson_interval(2, 3)
    assert (out.loc["back", "converged_ci_low_pct"], out.loc["back", "converged_ci_high_pct"]) == (100 * low, 100 * high)
    assert out.loc["none", "env_steps_to_threshold_median"] == math.inf  # 2 of 3 never reached it
    assert out.loc["back", "env_steps_to_threshold_median"] == 120.0  # [80, 120, inf]: the middle one
    assert out.loc["pbrs", "final_eval_return"] == 7.0
    raw = [stats.compare_means(np.array(f), np.array([0.0, 1.0, 2.0]))["p_value"] for f in ([5.0, 6.0, 7.0], [0.5, 1.5, 2.5])]
    assert [out.loc["pbrs", "p_vs_none"], out.loc["back", "p_vs_none"]] == raw
    assert np.allclose([out.loc["pbrs", "p_vs_none_adjusted"], out.loc["back", "p_vs_none_adjusted"]],
                       sps.false_discovery_control(raw))
    assert min(raw[1], 1.0) <= out.loc["back", "p_vs_none_adjusted"] <= 1.0 and np.isnan(out.loc["none", "p_vs_none"])


def test_tuning_picks_the_best_seed_averaged_return():
    import pandas as pd

    from pba_bench.report import suite

    runs = pd.DataFrame({"algo.name": ["ac_nn"] * 5, "scheme.name": ["none"] * 4 + ["pbrs"], "algo.lr_actor": [1e-3, 1e-3, 1e-4, 1e-4, 1e-2],
                         "algo.lr_critic": [1e-2] * 5, "mean_return_all": [1.0, 5.0, 2.0, 3.0, 99.0]})
    keys, scores = suite.tuning_scores(runs)
    assert keys == ["algo.lr_actor", "algo.lr_critic"]
    best = scores.loc[scores["score"].idxmax()]
    assert (best["algo.lr_actor"], best["score"], best["seeds"]) == (1e-3, 3.0, 2)  # pbrs never counts


@pytest.mark.parametrize("argument", ["--with-sb3-default", "extra"])
def test_suite_script_rejects_an_unknown_argument_before_any_work(tmp_path, argument):
    script = Path(__file__).resolve().parents[1] / "scripts" / "suite.sh"
    result = subprocess.run(["bash", str(script), argument], capture_output=True, text=True,
                            env={"PATH": "/usr/bin:/bin", "OUT": str(tmp_path / "suite")}, timeout=30)
    assert result.returncode == 2
    assert f"unknown argument '{argument}'" in result.stderr
    assert "allowed: none, --with-sb3-defaults" in result.stderr
    assert not (tmp_path / "suite").exists()  # nothing started


ROOT = Path(__file__).resolve().parents[1]
SB3_DEFAULTS_SWEEPS = [ROOT / "outputs/suite" / t / "sb3" for t in ("cartpole", "acrobot", "mountain_car_v0")]


@pytest.mark.parametrize("sweep", SB3_DEFAULTS_SWEEPS, ids=lambda p: p.parent.name)
def test_the_untuned_sb3_runs_promise_reruns_on_the_cpu_that_made_them(sweep):
    """Their records carry no cpu; the MANIFEST they were made under (the sweep's own, historic one)
    names the Intel Xeon, not the AMD EPYC of the suite's later MANIFEST."""
    from pba_bench import build, machine, packed, rerun
    from pba_bench.report.collect import run_dirs

    assert machine.manifest_cpu(ROOT / "outputs/suite") == "AMD EPYC"  # the extension's machine
    with packed.readable(sweep) as folder:
        runs = run_dirs(Path(folder))
        assert len(runs) == 30
        for run in runs:
            _, record = build.read_recorded_data(run / "config.yaml")
            assert "cpu" not in record
            assert rerun.made_on(sweep / run.relative_to(folder), record) == "Intel(R) Xeon(R) Processor"
