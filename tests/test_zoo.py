"""algo.preset=zoo and step budgets: the RL Zoo's entries written into the config before validation,
its strings turned into what SB3 takes, and runs that stop at max_env_steps."""

import subprocess
import sys

import numpy as np
import pytest

from composing import compose
from pba_bench import build, files, sweep, zoo
from pba_bench.errors import PbaBenchError
from pba_bench.trainers import sb3

pytest.importorskip("stable_baselines3")
if not zoo.installed():
    pytest.skip("needs the zoo extra (rl_zoo3)", allow_module_level=True)

PPO_CARTPOLE = ["env=cartpole", "algo=sb3_ppo", "algo.preset=zoo", "scheme=none"]


def resolved(overrides: list[str]):
    return build.with_presets(compose(overrides), overrides)


def test_the_zoo_entry_is_written_into_the_config():
    cfg = resolved([*PPO_CARTPOLE, "budget=zoo"])
    entry = zoo.entries("sb3_ppo")["CartPole-v1"]  # the Zoo's own file, as the installed rl_zoo3 ships it
    assert (cfg.algo.n_envs, cfg.algo.gamma, cfg.algo.normalize) == (entry["n_envs"], entry["gamma"], False)
    assert cfg.algo.gamma == 0.98  # the entry's, not the schema's 0.99
    assert cfg.algo.hyperparams["learning_rate"] == "lin_0.001" and cfg.algo.hyperparams["n_steps"] == 32
    assert cfg.max_env_steps == 100_000
    build.check(cfg)


def test_the_command_line_wins_over_the_entry():
    cfg = resolved([*PPO_CARTPOLE, "algo.gamma=0.9", "algo.n_envs=4", "+algo.hyperparams.n_epochs=3",
                    "budget=zoo", "max_env_steps=2000"])
    assert (cfg.algo.gamma, cfg.algo.n_envs, cfg.max_env_steps) == (0.9, 4, 2000)
    assert cfg.algo.hyperparams["n_epochs"] == 3 and cfg.algo.hyperparams["n_steps"] == 32


def test_mountain_car_reads_the_continuous_entry_and_normalises():
    cfg = resolved(["env=mountain_car", "algo=sb3_a2c", "algo.preset=zoo", "scheme=back"])
    assert cfg.algo.normalize is True and cfg.algo.n_envs == 4 and cfg.algo.hyperparams["use_sde"] is True


def test_without_a_preset_nothing_changes():
    overrides = ["env=cartpole", "algo=sb3_ppo", "scheme=none"]
    assert resolved(overrides) == build.with_presets(compose(overrides), [])
    assert resolved(overrides).algo.gamma == 0.99 and resolved(overrides).max_env_steps is None


@pytest.mark.parametrize("overrides, message", [
    (["env=gym", "env.id=FrozenLake-v1", "algo=sb3_ppo", "algo.preset=zoo", "scheme=none"],
     "algo.preset=zoo is not allowed: the RL Zoo has no ppo entry for FrozenLake-v1; it has one for Acrobot-v1"),
    (["env=cartpole", "algo=sb3_ppo", "scheme=none", "budget=zoo"],
     "budget=zoo is not allowed: with algo.preset=zoo"),
    (["env=cartpole", "algo=ac_nn", "scheme=none", "algo.preset=zoo"], "Could not override 'algo.preset'"),
    (["env=cartpole", "algo=ac_nn", "scheme=none", "max_env_steps=1000"],
     "max_env_steps=1000 is not allowed: null for algo=ac_nn (a step budget is for algo=sb3_a2c or"),
    ([*PPO_CARTPOLE, "max_env_steps=1001"], "max_env_steps=1001 is not allowed: a multiple of algo.n_envs=8"),
    (["env=cartpole", "algo=sb3_ppo", "scheme=none", "algo.preset=tuned"],
     "algo.preset=tuned is not allowed: one of ['sb3', 'zoo']"),
    (["env=cartpole", "algo=sb3_ppo", "scheme=none", "budget=steps"], "budget=steps is not allowed"),
    (["env=cartpole", "algo=sb3_ppo", "scheme=none", "algo.normalize=yes"], "algo.normalize=yes is not allowed"),
    (["env=cartpole", "algo=sb3_ppo", "scheme=none", "+algo.hyperparams.learning_rate=fast"],
     "algo.hyperparams.learning_rate=fast is not allowed: a number or lin_<number>"),
    (["env=cartpole", "algo=sb3_ppo", "scheme=none", "+algo.hyperparams.n_envs=2"],
     "algo.hyperparams.n_envs=2 is not allowed"),
])
def test_bad_presets_and_budgets_are_one_line_before_any_work(overrides, message):
    with pytest.raises(Exception) as err:
        build.check(resolved(overrides))
    assert message in str(err.value)


def test_lin_schedules_and_policy_kwargs_strings_as_the_zoo_writes_them():
    kwargs = zoo.constructor_kwargs({"learning_rate": "lin_0.001", "clip_range": 0.2,
                                     "policy_kwargs": "dict(net_arch=[256, 256], activation_fn=nn.ReLU)"})
    assert kwargs["learning_rate"](1.0) == 0.001 and kwargs["learning_rate"](0.25) == 0.00025
    assert kwargs["clip_range"] == 0.2
    import torch.nn as nn
    assert kwargs["policy_kwargs"] == {"net_arch": [256, 256], "activation_fn": nn.ReLU}
    for bad in ("__import__('os').system('true')", "dict(a=open('x'))", "nn.Module.__subclasses__()",
                "nn.__builtins__['exec']('import os', nn.__dict__)", "dict(**nn.__dict__)", "[x for x in ()]"):
        with pytest.raises(PbaBenchError, match="algo.hyperparams.policy_kwargs=.* is not allowed: .*allowed: literals"):
            zoo.constructor_kwargs({"policy_kwargs": bad})


def test_reading_the_zoo_does_not_import_rl_zoo3():
    code = ("import sys; from pba_bench import zoo; zoo.preset('sb3_ppo', 'CartPole-v1'); "
            "print('rl_zoo3' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


class _Recorded:
    def __init__(self, lengths):
        self.curve = {"length": list(lengths), "env_return": [float(k) for k in lengths]}


def test_episodes_of_several_envs_are_merged_in_the_order_they_ended_ties_by_env_index():
    # env 0 ends at steps 3, 5; env 1 at 2, 5; env 2 at 5
    curve, order, vec_steps = sb3.merged_curve([_Recorded([3, 2]), _Recorded([2, 3]), _Recorded([5])])
    assert order == [(1, 0), (0, 0), (0, 1), (1, 1), (2, 0)]
    assert curve["length"] == [2, 3, 2, 3, 5]
    assert vec_steps == [2, 3, 5, 5, 5]


def test_the_summary_counts_every_envs_steps_at_the_converging_episodes_end():
    from pba_bench import metrics

    curve = {"env_return": np.array([1.0, 2.0, 3.0]), "reached_goal": np.zeros(3, bool), "length": np.array([2, 3, 2])}
    # two envs: episodes ended at VecEnv steps 2, 3, 4, i.e. after 4, 6 and 8 env steps in all
    summary = metrics.summarize(curve, {"converged": True, "episodes_to_converge": 2}, 8, np.array([4, 6, 8]))
    assert summary["env_steps_to_converge"] == 6 and summary["env_steps"] == 8
    never = metrics.summarize(curve, {"converged": False, "episodes_to_converge": None}, 8, np.array([4, 6, 8]))
    assert never["env_steps_to_converge"] is None
    assert "env_steps_to_converge" not in metrics.summarize(curve, {"converged": False, "episodes_to_converge": None})


def test_a_step_budget_run_stops_at_its_env_steps_and_ends_with_a_final_evaluation(tmp_path):
    overrides = ["env=cartpole", "algo=sb3_ppo", "scheme=pbrs", "algo.n_envs=2", "max_env_steps=512",
                 "+algo.hyperparams.n_steps=64", "+algo.hyperparams.batch_size=64", "eval_episodes=3"]
    cfg = resolved(overrides)
    from pba_bench import runner

    summary = runner.run(cfg, tmp_path / "run")
    assert summary["env_steps"] == 512 and summary["final_eval_return"] > 0
    curve = files.read_curve(tmp_path / "run")
    assert len(curve) == summary["episodes"] and curve["length"].sum() <= 512
    assert sweep.incomplete_reason(tmp_path / "run", cfg) is None
    assert "env_steps_to_converge" in summary  # two envs: the summary counts both envs' steps
    result = sb3.train_run(build.make_run(cfg))
    ends = result.episode_end_steps  # each env's episodes end at its lengths' running sum, times 2 envs
    assert len(ends) == len(curve) and (np.diff(ends) >= 0).all() and (ends % 2 == 0).all() and ends[-1] <= 512
    assert (ends >= np.cumsum(curve["length"])).all() and ends[0] == 2 * curve["length"][0]  # finished steps <= all
    again = runner.run(cfg, tmp_path / "again")
    assert files.read_curve(tmp_path / "again").equals(curve) and again["final_eval_return"] == summary["final_eval_return"]


def test_a_normalised_run_saves_its_statistics_and_its_greedy_policy_reads_them(tmp_path):
    cfg = resolved(["env=cartpole", "algo=sb3_a2c", "scheme=none", "algo.normalize=true", "max_env_steps=200"])
    run = build.make_run(cfg)
    result = sb3.train_run(run)
    assert set(result.saved) == {"model.zip", sb3.NORMALIZATION}
    scale = sb3.observation_scaler(result.saved)
    obs = np.array([[0.1, -0.2, 0.03, 0.4]], np.float32)
    assert not np.array_equal(scale(obs), obs) and np.isfinite(scale(obs)).all()
    act, _ = sb3.greedy(run, result)
    assert act(obs).shape == (1,)


def test_the_zoo_check_puts_our_final_evaluations_beside_the_published_numbers(tmp_path):
    from pba_bench import runner
    from pba_bench.report import zoo as zoo_report

    for seed in (0, 1):
        overrides = ["env=cartpole", "algo=sb3_ppo", "algo.preset=zoo", "scheme=none", f"seed={seed}",
                     "max_env_steps=256", "eval_episodes=2"]
        runner.run(resolved(overrides), tmp_path / f"seed={seed}")
    table = zoo_report.table([tmp_path])
    row = table.iloc[0]
    assert len(table) == 1 and (row.algo, row.env_id, row.scheme, row.seeds, row.env_steps) == \
        ("ppo", "CartPole-v1", "none", 2, 256)
    assert row.zoo_mean == 500.0 and row.zoo_n_timesteps == 100_000  # benchmark.md's row, as the CSV cites it
    assert "| ppo | CartPole-v1 | none | 2 | 256 |" in zoo_report.markdown(table)


def test_dqn_reads_its_entry_with_its_policy_kwargs_string():
    cfg = resolved(["env=cartpole", "algo=sb3_dqn", "algo.preset=zoo", "scheme=ahead", "budget=zoo"])
    assert cfg.max_env_steps == 50_000 and cfg.algo.n_envs == 1
    assert cfg.algo.hyperparams["policy_kwargs"] == "dict(net_arch=[256, 256])"  # as the Zoo writes it
    build.check(cfg)
