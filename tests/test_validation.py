"""Every value the config schema allows is either valid or rejected before any work, with one line
naming the key, the value and what is allowed (the table below), through the CLI as well."""

import subprocess
import sys

import pytest
from omegaconf import OmegaConf

from composing import compose
from pba_bench import build, config
from pba_bench.errors import ConfigError, PbaBenchError

SEED_RANGE = "an integer in [0, 4294967295]"

ADVICE = "scheme.advice_reward=pba_bench.examples.advice_grids:grid_good"

REJECTED = [
    (["algo=q_learning", "algo.exploration=greedy"],
     "algo.exploration=greedy is not allowed: one of ['epsilon_greedy', 'boltzmann']"),
    (["algo=sarsa", "algo.epsilon=1.5"], "algo.epsilon=1.5 is not allowed: a probability in [0, 1]"),
    (["algo=sarsa", "algo.epsilon_final=-0.1"], "algo.epsilon_final=-0.1 is not allowed: a probability in [0, 1]"),
    (["algo=q_learning", "algo.temperature=0"], "algo.temperature=0.0 is not allowed: a finite temperature > 0"),
    (["algo=q_learning", "algo.lr=2"], "algo.lr=2.0 is not allowed: a learning rate in (0, 1]"),
    (["algo=q_learning", "algo.q_init=one"],
     "algo.q_init=one is not allowed: one of ['zero', 'potential', 'action_potential']"),
    (["algo=q_learning", "algo.q_init=action_potential"],  # the aliased gridworld's look-ahead potential
     "scheme.action_potential=pba_bench.paper_potentials:puddle_jump_pba is not allowed with "
     "algo.q_init=action_potential: it differs between states that share an observation"),
    (["algo=q_learning", "experiment=wiewiora_equivalence"], "is not allowed with algo.q_init=action_potential"),
    (["algo=sarsa", "env=gym", "env.id=FrozenLake-v1", "scheme=none", "algo.q_init=potential"],
     "scheme.state_potential=None is not allowed: algo.q_init=potential needs a state potential"),
    (["algo=q_learning", "scheme=dpba"], "scheme.advice_reward=None is not allowed: scheme=dpba needs an advice reward"),
    (["algo=sarsa", "scheme=pies", "scheme.advice_reward=no.such:fn"], "scheme.advice_reward=no.such:fn cannot be imported"),
    (["algo=sarsa", "scheme=pies", "scheme.advice_reward=pba_bench.examples.corridor:closer"],
     "scheme.advice_reward=pba_bench.examples.corridor:closer has signature (obs, info), which cannot be called"),
    (["algo=sarsa", "scheme=dpba", ADVICE, "scheme.acts_on=phi"],
     "scheme.acts_on=phi is not allowed: one of ['q', 'q_plus_phi']"),
    (["algo=sarsa", "scheme=dpba", ADVICE, "scheme.advice_lr=0"], "scheme.advice_lr=0.0 is not allowed: a finite learning rate > 0"),
    (["algo=sarsa", "scheme=pies", ADVICE, "scheme.xi_episodes=0"], "scheme.xi_episodes=0 is not allowed: an integer >= 1"),
    (["scheme=dpba", ADVICE], "scheme=dpba is not allowed: algo=ac_tabular supports ['none', 'pbrs', 'ahead', 'back']"),
    (["env=cartpole", "algo=sb3_dqn", "scheme=ahead", "+algo.hyperparams.n_steps=3"],
     "algo.hyperparams.n_steps=3 is not allowed: 1 with scheme=ahead"),
    (["env=mountain_car", "algo=sb3_dqn"], "algo=sb3_dqn is not allowed: env=mountain_car has observations Box(2,) and "
     "actions Box(1,)"),
    (["seed=-1"], f"seed=-1 is not allowed: {SEED_RANGE}"),
    (["seed=4294967296"], f"seed=4294967296 is not allowed: {SEED_RANGE}"),
    (["algo=sb3_a2c", "scheme=back", "seed=-5"], f"seed=-5 is not allowed: {SEED_RANGE}"),
    (["env=mountain_car", "algo=ac_nn", "seed=-1"], f"seed=-1 is not allowed: {SEED_RANGE}"),
    (["episodes=0"], "episodes=0 is not allowed: an integer >= 1"),
    (["episodes=-3"], "episodes=-3 is not allowed: an integer >= 1"),
    (["batch_size=0"], "batch_size=0 is not allowed: an integer >= 1"),
    (["task=fly"], "task=fly is not allowed"),
    (["algo.lr_actor=0"], "algo.lr_actor=0.0 is not allowed: a finite learning rate > 0"),
    (["algo.lr_actor=inf"], "algo.lr_actor=inf is not allowed: a finite learning rate > 0"),
    (["algo.lr_critic=nan"], "algo.lr_critic=nan is not allowed: a finite learning rate > 0"),
    (["algo.gamma=0"], "algo.gamma=0.0 is not allowed: 0 < gamma <= 1"),
    (["algo.gamma=1.5"], "algo.gamma=1.5 is not allowed: 0 < gamma <= 1"),
    (["algo.gamma=nan"], "algo.gamma=nan is not allowed: 0 < gamma <= 1"),
    (["env.p_jump=nan"], "env.p_jump=nan is not allowed: a probability in [0, 1]"),
    (["env.p_jump=1.01"], "env.p_jump=1.01 is not allowed: a probability in [0, 1]"),
    (["env.max_episode_steps=0"], "env.max_episode_steps=0 is not allowed: an integer >= 1"),
    (["env.converge_window=0"], "env.converge_window=0 is not allowed: an integer >= 1"),
    (["env.converge_fraction=0"], "env.converge_fraction=0.0 is not allowed: a fraction in (0, 1]"),
    (["env.default_episodes=0"], "episodes=0 is not allowed: an integer >= 1"),
    (["scheme.terminal_potential=nan"], "scheme.terminal_potential=nan is not allowed"),
    (["experiment=soft_q_equivalence", "scheme.terminal_potential=inf"],
     "scheme.terminal_potential=inf is not allowed: a finite number"),
    (["+scheme.potential_kwargs.u1=high"], "potential scheme.potential=pba_bench.paper_potentials:puddle_jump_pba"),
    (["scheme=pbrs", "+scheme.potential_kwargs.u1=nan"], "returned nan"),
    (["env=mountain_car", "algo=ac_nn", "env.action_cost=inf"], "env.action_cost=inf is not allowed: a finite cost >= 0"),
    (["env=mountain_car", "algo=ac_nn", "env.converge_min_successes=11"],
     "env.converge_min_successes=11 is not allowed: an integer in [1, env.converge_window=10]"),
    (["env=mountain_car", "algo=ac_nn", "algo.hidden=[]"], "algo.hidden=[] is not allowed"),
    (["algo=soft_q", "scheme=pbrs", "algo.alpha=0"], "algo.alpha=0.0 is not allowed: a finite temperature > 0"),
    (["algo=soft_q", "scheme=pbrs", "algo.alpha=inf"], "algo.alpha=inf is not allowed: a finite temperature > 0"),
    (["algo=soft_q", "scheme=pbrs", "algo.lr=1.5"], "algo.lr=1.5 is not allowed: a learning rate in (0, 1]"),
    (["algo=sb3_a2c", "scheme=back", "algo.policy=NoSuchPolicy"],
     "algo.policy=NoSuchPolicy is not allowed: one of CnnPolicy, MlpPolicy, MultiInputPolicy"),
    (["env.puddle=lava"], "env.puddle=lava is not allowed: one of ['block', 'restart']"),
    (["env.aliased_cell=[1,2]"], "env.aliased_cell=[1, 2] is not allowed: one of [[8, 9], [9, 8]]"),
    (["env.goal_reward=nan"], "env.goal_reward=nan is not allowed: a finite number"),
    (["algo.actor_update=greedy"], "algo.actor_update=greedy is not allowed: one of ['softmax', 'taken_action']"),
    (["scheme.lookback_start=one"], "scheme.lookback_start=one is not allowed: one of ['zero', 'start_up']"),
    (["env=mountain_car", "algo=ac_nn", "scheme.lookback_start=start_up"],
     "scheme.lookback_start=start_up is not allowed: zero unless algo=ac_tabular"),
    (["algo=soft_q", "scheme=pbrs", "scheme.terminal_potential=20"],
     "scheme.terminal_potential=20.0 is not allowed: 0 (a non-zero terminal potential is only for algo=ac_tabular"),
    (["scheme=pbrs", "scheme.state_potential=no.such:fn"], "scheme.potential=no.such:fn cannot be imported"),
    (["setting=authors_code", "scheme=back", "+scheme.potential_kwargs.u9=1"],
     "scheme.potential=pba_bench.paper_potentials:puddle_jump_authors_pba has signature"),
]


@pytest.mark.parametrize("overrides, message", REJECTED, ids=[" ".join(o) for o, _ in REJECTED])
def test_every_rejected_value_names_its_key_and_what_is_allowed(overrides, message):
    cfg = compose(overrides)
    with pytest.raises(PbaBenchError) as err:
        build.check(cfg)
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_the_defaults_of_every_env_and_algo_pass():
    for overrides in ([], ["env=mountain_car", "algo=ac_nn"], ["algo=soft_q", "scheme=pbrs"],
                      ["algo=sb3_ppo", "scheme=none"], ["env=mountain_car", "algo=sb3_a2c"],
                      ["setting=authors_code"], ["setting=authors_code", "scheme=ahead"]):
        build.check(compose(overrides))


@pytest.mark.parametrize("args, message", [
    (["seed=-1"], f"seed=-1 is not allowed: {SEED_RANGE}"),
    (["-m", "seed=0,-1"], f"seed=-1 is not allowed: {SEED_RANGE}"),
    (["env=mountain_car", "algo=ac_nn", "seed=-1"], f"seed=-1 is not allowed: {SEED_RANGE}"),
    (["-m", "hydra/launcher=parallel", "hydra.launcher.n_jobs=0", "seed=0,1"],
     "hydra.launcher.n_jobs=0 is not allowed: a number of workers other than 0"),
    (["-m", "hydra/launcher=slurm", "hydra.launcher.timeout_min=0", "seed=0,1"],
     "hydra.launcher.timeout_min=0 is not allowed: an integer >= 1"),
    (["-m", "hydra.sweeper.max_batch_size=0", "seed=0,1"],
     "hydra.sweeper.max_batch_size=0 is not allowed: an integer >= 1, or null"),
    (["batch_spec=/no/such/spec.yaml"], "batch_spec=/no/such/spec.yaml is not allowed: it is set by the sweeper"),
    (["setting=authors"], "setting=authors is not a known choice; allowed: authors_code, paper_text"),
    (["-m", "setting=authors_code", "algo=soft_q", "scheme=pbrs"],
     "Key 'lr_actor' not in 'SoftQConfig' (setting=authors_code is defined for env=puddle_jump algo=ac_tabular and "
     "env=mountain_car algo=ac_nn"),
    (["setting=authors_code", "env=cartpole"], "setting=authors_code is not allowed: paper_text here: authors_code is "
     "defined for env=puddle_jump algo=ac_tabular and env=mountain_car algo=ac_nn only"),
    (["env=mountain_car", "algo.activation=sigmoid"],
     "algo.activation=sigmoid is not allowed: one of ['tanh', 'elu', 'relu']"),
    (["env=cartpole", "algo=ac_nn", "algo.input_scaling=standardize"], "algo.input_scaling=standardize is not allowed: "
     "env here: standardize draws uniformly from a Box with finite bounds, and env=gym env.id=CartPole-v1 observes"),
    (["env=cartpole", "algo=ac_nn", "algo.log_prob=clipped_density"], "algo.log_prob=clipped_density is not allowed: "
     "unclipped here: env=gym env.id=CartPole-v1 has Discrete(2) actions, no density to clip"),
    (["env=mountain_car", "algo.critic_hidden=[]"], "algo.critic_hidden=[] is not allowed: a list of layer sizes"),
])
def test_through_the_cli_bad_values_are_one_line_and_nothing_trains(tmp_path, args, message):
    proc = subprocess.run([sys.executable, "-m", "pba_bench.cli", *args, "episodes=3"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [f"pba-bench: error: {message}"] or \
        (len(proc.stderr.strip().splitlines()) == 1 and message in proc.stderr), proc.stderr
    assert not list(tmp_path.rglob("curve.csv"))


def test_config_error_is_a_pba_bench_error():
    assert issubclass(ConfigError, PbaBenchError)
    with pytest.raises(ConfigError):
        config.validate(OmegaConf.merge(compose([]), {"seed": -1}))
