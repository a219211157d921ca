"""Looking at what was learned: saved policies, pba-bench-eval (CSV, video, policy map), per-update
diagnostics, divergence location, TensorBoard event files."""

import math

import numpy as np
import pandas as pd
import pytest

from composing import algo_overrides, compose
from pba_bench import evaluate, files, runner, sweep
from pba_bench.config import AcNNConfig
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.trainers.td_control import TdControlConfig
from pba_bench.envs import puddle_jump as pj
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.errors import EvalError
from pba_bench.trainers import ac_nn, ac_tabular, diagnostics, evaluation, registry, saved, td_control
from pba_bench.trainers import run as run_

# One short run per learner that saves a policy (its env, and its own keys).
LEARNERS = {
    "ac_tabular": ["episodes=20"],
    "soft_q": ["episodes=20", "scheme=pbrs"],
    "q_learning": ["episodes=20"],
    "sarsa": ["episodes=20"],
    "ac_nn": ["env=cartpole", "episodes=5", "algo.hidden=[8]"],
    "sb3_a2c": ["env=cartpole", "episodes=5"],
    "sb3_dqn": ["env=cartpole", "episodes=5", "scheme=ahead"],
}


def train(tmp_path, overrides, name="run"):
    cfg = compose(overrides)
    run_dir = tmp_path / name
    runner.run(cfg, run_dir)
    return run_dir


@pytest.mark.parametrize("algo", list(LEARNERS))
def test_every_learner_saves_a_policy_that_eval_plays_as_its_last_evaluation_point(tmp_path, algo):
    run_dir = train(tmp_path, [*algo_overrides(algo), *LEARNERS[algo], "eval_every=100", "eval_episodes=4"])
    assert saved.exists(run_dir)
    names = set(saved.sizes(run_dir))
    assert names == ({"model.zip"} if algo.startswith("sb3") else {saved.POLICY})
    out = evaluate.evaluate(run_dir, 4)
    stored = pd.read_csv(run_dir / files.EVAL)
    # the saved final policy, played on the run's evaluation seeds, is the run's last evaluation point
    assert out["return_mean"] == pytest.approx(stored["return_mean"].iloc[-1], rel=0, abs=1e-9)
    text = (run_dir / "eval_4.csv").read_bytes()
    evaluate.evaluate(run_dir, 4)
    assert (run_dir / "eval_4.csv").read_bytes() == text  # same seed, same bytes


def test_the_policy_file_has_the_same_bytes_for_the_same_parameters():
    a = saved.npz_bytes({"theta": np.arange(6.0).reshape(2, 3), "V": np.zeros(2)})
    b = saved.npz_bytes({"theta": np.arange(6.0).reshape(2, 3), "V": np.zeros(2)})
    assert a == b
    assert saved.npz_bytes({"theta": np.ones(1)}) != saved.npz_bytes({"theta": np.zeros(1)})


def test_ac_nn_saves_each_members_actor_and_critic_alone_even_from_a_batch():
    algo = AcNNConfig(hidden=[8])
    env = MountainCarConfig(max_episode_steps=30)
    alone = ac_nn.train(env, "back", algo, 3, 2)
    batch = ac_nn.train_batch(env, [ac_nn.Member("none", algo, 1), ac_nn.Member("back", algo, 3)], 2)
    assert set(alone.params) == {"actor", "critic"}
    for k in ("actor", "critic"):
        assert alone.params[k].tobytes() == batch[1].params[k].tobytes()
    assert alone.params["actor"].size == 2 * 8 + 8 + 8 * 2 + 2 and alone.params["critic"].size == 2 * 8 + 8 + 8 + 1


def test_a_saved_policy_is_not_part_of_completeness_and_a_retrain_removes_a_stale_one(tmp_path):
    run_dir = train(tmp_path, ["episodes=5"])
    cfg = compose(["episodes=5"])
    (run_dir / saved.POLICY).unlink()
    assert sweep.is_complete(run_dir, cfg)  # a committed run has no policy and is complete
    stale = tmp_path / "run" / saved.SNAPSHOTS / "3"
    stale.mkdir(parents=True)
    (stale / saved.POLICY).write_bytes(b"old")
    (run_dir / saved.POLICY).write_bytes(b"old")  # a stale final policy too
    runner.run(compose(["episodes=5", "save_policy=false"]), run_dir)
    assert not saved.exists(run_dir) and not (run_dir / saved.SNAPSHOTS).exists()


def test_snapshots_are_the_policy_a_shorter_run_ends_with(tmp_path):
    run_dir = train(tmp_path, ["episodes=30", "save_every=10"])
    assert sorted(p.name for p in (run_dir / saved.SNAPSHOTS).iterdir()) == ["10", "20"]
    short = ac_tabular.train(PuddleJumpConfig(), "back", AcTabularConfig(), 0, 10)
    snap = saved.load(run_dir, 10)
    assert np.array_equal(snap["theta"], short.params["theta"]) and np.array_equal(snap["V"], short.params["V"])
    out = evaluate.evaluate(run_dir, 3, snapshot=20)
    assert out["csv"].name == "eval_3_snapshot20.csv"


def test_identity_ignores_the_inspection_keys():
    base = sweep.result_config(compose([]))
    for extra in (["logger=tensorboard"], ["save_every=7"], ["save_policy=false"]):
        assert sweep.result_config(compose(extra)) == base


@pytest.mark.parametrize("overrides, message", [
    (["logger=wandb"], "logger=wandb is not allowed: one of ['none', 'tensorboard']"),
    (["save_every=-1"], "save_every=-1 is not allowed"),
    (["save_every=5", "save_policy=false"], "save_every=5 is not allowed: 0 with save_policy=false"),
])
def test_bad_inspection_keys_are_one_line(overrides, message):
    from pba_bench import build
    from pba_bench.errors import ConfigError

    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        build.make_run(compose(overrides))


def test_eval_of_a_run_without_a_policy_is_one_line(tmp_path):
    run_dir = train(tmp_path, ["episodes=3", "save_policy=false"])
    with pytest.raises(EvalError, match="no saved policy .* save_policy=true"):
        evaluate.evaluate(run_dir, 3)


def test_eval_cli_reports_and_exits_2_for_runs_it_cannot_evaluate(tmp_path, capsys):
    train(tmp_path, ["episodes=3"], "good")
    train(tmp_path, ["episodes=3", "save_policy=false"], "bare")
    with pytest.raises(SystemExit) as exc:
        evaluate.main([str(tmp_path), "--episodes", "2"])
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    assert "good: 2 episodes: return" in out and "eval_2.csv" in out
    assert err.count("\n") == 1 and "bare: no saved policy" in err


def test_sampled_policy_draws_from_the_softmax():
    probs = np.array([[0.0, 1.0, 0.0], [0.5, 0.0, 0.5]])
    act = evaluation.sampled_table_policy(probs, np.random.default_rng(0))
    assert (act(np.zeros(50, np.int64)) == 1).all()
    draws = act(np.ones(4000, np.int64))
    assert set(np.unique(draws)) == {0, 2} and abs((draws == 0).mean() - 0.5) < 0.03


def test_policy_map_draws_the_gridworld_and_refuses_other_envs(tmp_path):
    run_dir = train(tmp_path, ["episodes=20"])
    out = evaluate.evaluate(run_dir, 2, draw_map=True)
    assert out["policy_map"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    grid = pj.grid(PuddleJumpConfig())
    assert (grid.obs_of_cell[pj.PUDDLE_ROW] == -1).all() and grid.obs_of_cell[9, 8] == grid.obs_of_cell[8, 9]
    other = train(tmp_path, ["env=cartpole", "algo=ac_nn", "episodes=2", "algo.hidden=[4]"], "cartpole")
    with pytest.raises(EvalError, match="--policy-map needs a grid env"):
        evaluate.evaluate(other, 2, draw_map=True)


def test_the_gridworld_renders_its_own_frames():
    env = pj.make(PuddleJumpConfig(), render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (pj.SIZE * pj.CELL_PX, pj.SIZE * pj.CELL_PX, 3) and frame.dtype == np.uint8
    px = pj.CELL_PX
    bottom_left = frame[-px + px // 2, px // 2]  # the start cell holds the agent: dark
    assert tuple(bottom_left) == pj.COLOURS["agent"]
    assert tuple(frame[(pj.SIZE - 1 - pj.PUDDLE_ROW) * px + px // 2, 3 * px + px // 2]) == pj.COLOURS["puddle"]


@pytest.mark.slow  # encodes videos (pytest -m slow; .ci/run runs it)
@pytest.mark.parametrize("overrides", [["episodes=20"], ["env=mountain_car", "algo=ac_nn", "episodes=2",
                                                         "env.max_episode_steps=60"]])
def test_eval_films_playable_videos(tmp_path, overrides):
    import imageio_ffmpeg

    run_dir = train(tmp_path, overrides)
    out = evaluate.evaluate(run_dir, 2, video=True)
    (video,) = out["videos"]
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(video))
    length = int(pd.read_csv(out["csv"])["length"].iloc[0])
    assert video.parent == run_dir / evaluate.VIDEOS and frames == length + 1  # the reset frame, then one per step


def test_tabular_diagnostics_of_one_step_by_hand():
    env = PuddleJumpConfig(max_episode_steps=1)
    result = ac_tabular.train(env, "pbrs", AcTabularConfig(gamma=0.9), 0, 1)
    (F,) = result.curve["shaped_return"] - result.curve["env_return"]
    r = float(result.curve["env_return"][0])
    d = result.diagnostics
    # V = 0 and theta = 0 at the first step: delta = r + F, the value 0, a uniform policy over 5 actions
    assert d["td_error_abs"][0] == pytest.approx(abs(r + F), abs=1e-15)
    assert d["value"][0] == 0.0 and d["entropy"][0] == pytest.approx(math.log(5), abs=1e-15)
    assert d["shaping_abs"][0] == pytest.approx(abs(F), abs=1e-15)


def test_the_exploration_column_is_epsilons_schedule():
    algo = TdControlConfig(name="q_learning", epsilon=0.5, epsilon_final=0.1)
    result = td_control.train_run(run_.of(PuddleJumpConfig(), "back", algo, 0, 4))
    assert np.allclose(result.diagnostics["exploration"], [0.5, 0.4, 0.3, 0.2])
    uniform = td_control.train_run(run_.of(PuddleJumpConfig(max_episode_steps=1), "none",
                                           TdControlConfig(name="q_learning", epsilon=1.0, epsilon_final=1.0), 0, 1))
    assert uniform.diagnostics["entropy"][0] == pytest.approx(math.log(5), abs=1e-15)  # epsilon 1: uniform


def test_diagnostics_do_not_change_a_training_byte(tmp_path):
    # the committed records' reruns say so for every learner; here: the curve beside its diagnostics
    run_dir = train(tmp_path, ["episodes=10"])
    diag = pd.read_csv(run_dir / files.DIAGNOSTICS)
    assert list(diag.columns) == ["episode", *diagnostics.TABULAR] and len(diag) == 10
    again = ac_tabular.train(PuddleJumpConfig(), "back", AcTabularConfig(), 0, 10)
    assert files.curve_bytes(run_dir) == files.curve_csv_text(again.curve).encode()


def test_a_diverged_run_records_where():
    algo = AcNNConfig(hidden=[4], lr_actor=1e30, lr_critic=1e30)
    result = ac_nn.train(MountainCarConfig(max_episode_steps=50), "none", algo, 0, 3)
    assert result.status == "diverged"
    assert result.diverged_at["episode"] >= 1 and 1 <= result.diverged_at["step"] <= 50


def test_tensorboard_event_files_hold_every_curve_and_diagnostics_column(tmp_path):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    run_dir = train(tmp_path, ["episodes=12", "logger=tensorboard", "eval_every=6"])
    events = EventAccumulator(str(run_dir / "tensorboard"))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    curve = pd.read_csv(run_dir / files.CURVE)
    diag = pd.read_csv(run_dir / files.DIAGNOSTICS)
    want = {f"curve/{c}" for c in curve.columns[1:]} | {f"diagnostics/{c}" for c in diag.columns[1:]}
    assert want <= tags and "eval/return_mean" in tags
    values = [e.value for e in events.Scalars("diagnostics/td_error_abs")]
    assert [e.step for e in events.Scalars("diagnostics/td_error_abs")] == list(range(1, 13))
    assert np.allclose(values, diag["td_error_abs"], rtol=1e-6)  # TensorBoard stores float32
    assert "tensorboard" not in {p.name for p in train(tmp_path, ["episodes=3"], "off").iterdir()}


def test_every_learner_with_a_greedy_policy_has_a_sampled_one():
    for name, spec in registry.ALGOS.items():
        assert (spec.greedy is None) == (spec.sampler is None), name


def test_the_report_draws_the_median_td_error_per_scheme(tmp_path):
    from pba_bench.report import report

    dirs = [train(tmp_path / "sweep", ["episodes=8", f"scheme={s}", f"seed={seed}"], f"{s}{seed}")
            for s in ("none", "back") for seed in (0, 1)]
    out = report([tmp_path / "sweep"], tmp_path / "report")
    assert tmp_path / "report" / "diagnostics.png" in out["outputs"]
    medians = pd.read_csv(tmp_path / "report" / "diagnostics_medians.csv")
    back = medians[medians.group == "scheme=back"]
    runs = [pd.read_csv(d / files.DIAGNOSTICS)["td_error_abs"] for d in dirs[2:]]
    assert np.allclose(back["median_td_error_abs"], np.median(np.stack(runs), axis=0))


def test_td_controls_sampled_policy_is_its_behaviour_at_the_final_epsilon():
    from pba_bench.trainers.result import RunResult

    acting = np.array([[0.0, 2.0, 1.0], [5.0, 5.0, 0.0]])
    result = RunResult(curve={}, env_steps=0, params={"acting": acting})
    run = run_.of(PuddleJumpConfig(), "none", TdControlConfig(name="q_learning", epsilon_final=0.0), 0, 1)
    act, _ = td_control.sampler(run, result, np.random.default_rng(1))
    assert (act(np.zeros(100, np.int64)) == 1).all()  # epsilon 0: the greedy action
    tied = act(np.ones(2000, np.int64))
    assert set(np.unique(tied)) == {0, 1} and abs((tied == 0).mean() - 0.5) < 0.04  # ties shared, as in training


def test_the_loops_entropies_equal_minus_sum_p_log_p():
    from scipy.stats import entropy

    from pba_bench.trainers.tabular_policy import boltzmann_row

    rng = np.random.default_rng(0)
    probs = np.empty(5)
    for temperature in (1.0, 0.3, 7.0):
        table = rng.normal(scale=4.0, size=(3, 5))
        soft = boltzmann_row.py_func(table, 1, temperature, probs)
        got = diagnostics.softmax_entropy.py_func(table, 1, temperature, probs, soft)
        assert got == pytest.approx(entropy(probs), rel=1e-12)
    values = np.array([[1.0, 3.0, 3.0, -2.0, 0.5]])
    for eps in (0.0, 0.2, 1.0):  # epsilon-greedy with a tie between two greedy actions
        want = entropy([eps / 5 + ((1 - eps) / 2 if v == 3.0 else 0.0) for v in values[0]])
        entropies = np.zeros(6)
        td_control.epsilon_entropies.py_func(eps, entropies)
        got = td_control.behaviour_entropy.py_func(values, 0, 1.0, probs, entropies)
        assert got == pytest.approx(want, rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("overrides", [[], ["algo=q_learning"], ["algo=soft_q", "scheme=pbrs"],
                                       ["env=cartpole", "algo=ac_nn", "episodes=3", "algo.hidden=[4]"]])
def test_diagnostics_false_records_none_and_trains_the_same_bytes(tmp_path, overrides):
    on = train(tmp_path, ["episodes=6", *overrides], "on")
    off = train(tmp_path, ["episodes=6", *overrides, "diagnostics=false"], "off")
    assert (on / files.DIAGNOSTICS).is_file() and not (off / files.DIAGNOSTICS).exists()
    assert files.curve_bytes(on) == files.curve_bytes(off)
    assert saved.load(on).keys() == saved.load(off).keys()
    assert all(np.array_equal(v, saved.load(off)[k]) for k, v in saved.load(on).items())
