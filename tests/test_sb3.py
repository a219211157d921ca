"""Stable-Baselines3 on the shaping wrappers: exact episode counts, deterministic, reported like the rest."""

import subprocess
import sys
import tempfile

import numpy as np
import pandas as pd
import pytest

from pba_bench import files, potentials
from pba_bench.config import Sb3Config
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs.mountain_car import MountainCarConfig
from pba_bench.potentials import Potential
from pba_bench.trainers import sb3

pytest.importorskip("stable_baselines3")  # the dev extra installs it; a bare install may not


def test_a_run_has_one_row_per_episode_and_is_deterministic():
    env, algo = PuddleJumpConfig(max_episode_steps=60), Sb3Config()
    first = sb3.train(env, "back", algo, 3, 6)
    again = sb3.train(env, "back", algo, 3, 6)
    assert len(first.curve["length"]) == 6 and first.env_steps == first.curve["length"].sum()
    assert files.curve_csv_text(first.curve) == files.curve_csv_text(again.curve)
    assert files.curve_csv_text(sb3.train(env, "back", algo, 4, 6).curve) != files.curve_csv_text(first.curve)


def test_env_return_is_the_envs_and_the_shaping_telescopes():
    # A constant potential c with gamma = 1: F = 0 on every step except the terminal one (0 - c).
    c = 2.5
    scheme = potentials.Scheme("pbrs", Potential("const", "state", lambda obs, info: c))
    result = sb3.train(PuddleJumpConfig(max_episode_steps=200), scheme, Sb3Config(gamma=1.0), 0, 8)
    gap = result.curve["shaped_return"] - result.curve["env_return"]
    assert result.curve["reached_goal"].any() and not result.curve["reached_goal"].all()
    assert np.allclose(gap, np.where(result.curve["reached_goal"], -c, 0.0), atol=1e-9)


@pytest.mark.parametrize("name", ["sb3_a2c", "sb3_ppo"])
def test_mountain_car_curve_has_the_trainers_columns(name):
    algo = Sb3Config(name=name, hyperparams={"n_steps": 32, "batch_size": 32} if name == "sb3_ppo" else {})
    result = sb3.train(MountainCarConfig(max_episode_steps=100), "pbrs", algo, 0, 3)
    assert list(result.curve) == ["env_return", "shaped_return", "length", "reached_goal", "max_position",
                                  "mean_abs_action"]
    assert len(result.curve["length"]) == 3 and (result.curve["mean_abs_action"] <= 1).all()


@pytest.mark.slow  # end to end (pytest -m slow; .ci/run runs it)
def test_cli_sweep_of_sb3_runs_reaches_the_report(tmp_path):
    cmd = [sys.executable, "-m", "pba_bench.cli", "-m", "algo=sb3_a2c", "scheme=none,back", "seed=0",
           "episodes=3", "env.max_episode_steps=50", "name=sb3"]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(tmp_path / "outputs/sweeps/sb3/convergence_table.csv")
    assert sorted(table["scheme.name"]) == ["back", "none"]


@pytest.mark.parametrize("verbose", [0, 1])
def test_a_run_leaves_no_logger_folder_and_keeps_sb3s_table_with_verbose(tmp_path, monkeypatch, capsys, verbose):
    # SB3's own logger would make an empty tempdir/SB3-<time> folder at every learn()
    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    algo = Sb3Config(hyperparams={"verbose": verbose, "n_steps": 1})  # A2C's table every 100 updates
    sb3.train(PuddleJumpConfig(max_episode_steps=60), "back", algo, 3, 3)
    assert not list(tmp_path.glob("SB3-*"))
    assert ("time/" in capsys.readouterr().out) == bool(verbose)  # SB3's stdout table, as without our logger
