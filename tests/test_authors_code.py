"""The authors' notebook settings (``setting=authors_code``), each option by hand, and compiled ==
plain for every option. Facts from AC_Puddle_Jump.ipynb (baicenxiao/Shaping-Advice), in this
repo's coordinates: docs/configuration.md#settings."""

from pathlib import Path

import numpy as np
import pytest

from composing import compose
from pba_bench import build, exact, potentials, shaping
from pba_bench import paper_potentials as pp
from pba_bench.trainers.ac_tabular import AcTabularConfig
from pba_bench.envs.puddle_jump import PuddleJumpConfig
from pba_bench.envs import puddle_jump as pj
from pba_bench.trainers import ac_tabular

UP, DOWN, LEFT, RIGHT, JUMP = range(5)

# The notebook's potentials typed out per row y (the action order here: up, down, left, right, jump).
AUTHORS_PBRS_BY_ROW = [2, 2, 0, 20, 20, 20, 20, 20, 20, 20]
_ROW3_8 = [[35, 10, 10, 35, 10]] * 9 + [[60, 10, 10, 10, 10]]  # x = 0..8, then x = 9
AUTHORS_PBA = np.array(
    [[[2, 2, 2, 2, 2]] * 10,            # y = 0
     [[1, 1, 1, 1, 6]] * 10,            # y = 1: jump 6
     [[0, 0, 0, 0, 0]] * 10,            # y = 2: the puddle
     *[_ROW3_8] * 6,                    # y = 3..8
     [[10, 10, 10, 60, 10]] * 10],      # y = 9: right 60
    dtype=float).reshape(100, 5)        # index 10*y + x


def test_authors_potentials_equal_the_typed_out_tables_at_every_observation():
    for obs in range(100):
        assert pp.puddle_jump_authors_pbrs(obs, {}) == AUTHORS_PBRS_BY_ROW[obs // 10], obs
        for a in range(5):
            assert pp.puddle_jump_authors_pba(obs, a, {}) == AUTHORS_PBA[obs, a], (obs, a)
    assert pp.puddle_jump_authors_pbrs(pj.GOAL_STATE, {}) == 20.0  # phi(goal) = 20, as in the notebook


def test_authors_pba_reads_the_observation_so_the_aliased_cell_gets_its_twins_advice():
    pba = potentials.resolve("pba_bench.paper_potentials:puddle_jump_authors_pba", "action")
    _, phi_sa = pj.potential_tables(pba, True, (9, 8))
    assert phi_sa[pj.state_index(9, 8)].tolist() == [10, 10, 10, 60, 10]  # (8,9)'s "right"
    _, unaliased = pj.potential_tables(pba, False, (9, 8))
    assert unaliased[pj.state_index(9, 8)].tolist() == [60, 10, 10, 10, 10]  # its own "up"


def restart_spec(x, y, a):
    """The notebook's moves: up from row 1 and down from row 3 go back to the start."""
    if (a == UP and y == 1) or (a == DOWN and y == 3):
        return (0, 0)
    return None


@pytest.mark.parametrize("a", range(5))
def test_restart_puddle_cell_by_cell(a):
    block, _ = pj.geometry("block")
    restart, random_jump = pj.geometry("restart")
    for s in range(100):
        x, y = pj.cell(s)
        if y == pj.PUDDLE_ROW:  # never occupied: no move starts there
            continue
        expected = restart_spec(x, y, a)
        if expected is None:
            assert restart[s, a] == block[s, a], (x, y, a)
        else:
            assert pj.cell(int(restart[s, a])) == expected, (x, y, a)
    assert np.array_equal(random_jump, pj.geometry("block")[1])  # jumps are unchanged


def test_restart_env_step_goal_reward_and_reversed_alias():
    env = pj.PuddleJumpEnv(p_jump=1.0, puddle="restart", aliased_cell=(9, 8), goal_reward=1000.0)
    env.reset(seed=0, options={"state": (4, 1)})
    obs, reward, terminated, _, info = env.step(UP)
    assert info["state"] == (0, 0) and obs == 0 and reward == -0.05 and not terminated
    env.reset(options={"state": (9, 8)})
    assert env._observe()[0] == pj.state_index(8, 9)  # (9,8) is observed as (8,9)
    obs, reward, terminated, _, _ = env.step(UP)
    assert terminated and reward == 1000.0 and obs == pj.GOAL_STATE
    assert env.reset(options={"state": (8, 9)})[0] == pj.state_index(8, 9)  # (8,9) observed as itself


def test_exact_model_follows_the_options():
    paper = pj.exact_model(0.2, True)
    authors = pj.exact_model(0.2, True, pj.Layout(True, "restart", (9, 8), 1000.0))
    assert authors.P[pj.state_index(4, 1), UP, 0] == 1.0 and paper.P[pj.state_index(4, 1), UP, 0] == 0.0
    assert authors.P[pj.state_index(4, 3), DOWN, 0] == 1.0
    assert authors.R[pj.state_index(9, 8), UP] == 1000.0 and paper.R[pj.state_index(9, 8), UP] == 999.95
    assert authors.obs_of_state[pj.state_index(9, 8)] == pj.state_index(8, 9)
    assert authors.obs_of_state[pj.state_index(8, 9)] == pj.state_index(8, 9)
    # The optimal path never walks into the puddle: J* differs by the goal step's 0.05 only.
    j = [exact.optimal_return(m.P, m.R, m.start, m.terminal) for m in (paper, authors)]
    assert j[1] == pytest.approx(j[0] + 0.05, abs=1e-9)


def test_experiment_exact_follows_the_reversed_alias():
    cfg = compose(["experiment=exact", "setting=authors_code"])
    summary = pj.exact_analysis(build.to_objects(cfg)[0])
    assert list(summary["expected_visits"]) == ["(8, 9)", "(9, 8)"]  # the observed twin first
    assert summary["certified_optimal"]


def _one_step(actor_update, scheme="none", lookback_start="zero", gamma=1.0):
    # Seed 53 draws a0 = up at (0,0) (see test_ac_tabular); one step, truncated.
    env = PuddleJumpConfig(max_episode_steps=1)
    algo = AcTabularConfig(lr_actor=0.2, lr_critic=0.1, gamma=gamma, actor_update=actor_update)
    path = "pba_bench.paper_potentials:puddle_jump_authors_pba" if scheme != "none" else None
    sch = potentials.Scheme(scheme, potentials.resolve(path, "action") if path else None, lookback_start)
    return [trainer(env, sch, algo, 53, 1) for trainer in (ac_tabular.train, ac_tabular.train_reference)]


def test_taken_action_update_by_hand():
    for result in _one_step("taken_action"):
        theta, V = result.params["theta"], result.params["V"]
        delta = -0.05  # r + V(s') - V(s), both 0
        assert theta[0].tolist() == [0.2 * delta * (1 - 0.2), 0, 0, 0, 0]  # only the taken "up"
        assert V[0] == pytest.approx(0.1 * delta, rel=1e-15)
    for result in _one_step("softmax"):
        assert np.allclose(result.params["theta"][0], 0.2 * -0.05 * (np.eye(5)[UP] - 0.2), rtol=1e-15)


@pytest.mark.parametrize("start, phi_prev", [("zero", 0.0), ("start_up", 2.0)])
def test_lookback_first_step_term_by_hand(start, phi_prev):
    for result in _one_step("softmax", "back", start, gamma=0.9):
        delta = -0.05 + 2.0 - phi_prev / 0.9  # phi(start, up) = 2 with the authors' advice
        assert result.params["V"][0] == pytest.approx(0.1 * delta, rel=1e-12)
        assert result.curve["shaped_return"][0] == pytest.approx(-0.05 + 2.0 - phi_prev / 0.9, rel=1e-12)


def test_terminal_potential_enters_pbrs_at_the_goal_step_only():
    args = (shaping.PBRS, -0.05, 1.0, True, 20.0, 123.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert shaping.shaped_td(*args)[0] == pytest.approx(-0.05 - 20.0)
    assert shaping.shaped_td(*args, 20.0)[0] == pytest.approx(-0.05)
    alive = (shaping.PBRS, -0.05, 1.0, False, 20.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert shaping.shaped_td(*alive, 20.0) == shaping.shaped_td(*alive)
    # In training, with gamma = 1, PBRS telescopes: shaped - env return = phi(goal) - phi(start) = 20 - 2.
    cfg = compose(["setting=authors_code", "scheme=pbrs", "env.p_jump=1.0"])
    env, scheme, algo = build.check(cfg)
    curve = ac_tabular.train(env, scheme, algo, 3, 20).curve
    reached = curve["reached_goal"].astype(bool)
    assert reached.sum() >= 5
    assert np.allclose(curve["shaped_return"][reached] - curve["env_return"][reached], 18.0, atol=1e-9)


OPTIONS = {  # one override each, then all of them: the compiled loop must equal the plain one
    "restart": dict(env=dict(puddle="restart")),
    "reversed_alias": dict(env=dict(aliased_cell=[9, 8])),
    "goal_reward": dict(env=dict(goal_reward=1000.0)),
    "taken_action": dict(algo=dict(actor_update="taken_action")),
    "start_up": dict(scheme=dict(lookback_start="start_up")),
    "terminal_potential": dict(scheme=dict(terminal_potential=20.0)),
    "authors_potentials": dict(potential="authors"),
}


def _configs(option, scheme):
    env = dict(max_episode_steps=300)
    algo, sch = {}, {}
    spec = OPTIONS.get(option, {})
    env |= spec.get("env", {})
    algo |= spec.get("algo", {})
    sch |= spec.get("scheme", {})
    authors = spec.get("potential") == "authors"
    if option == "all":
        for s in OPTIONS.values():
            env |= s.get("env", {})
            algo |= s.get("algo", {})
            sch |= s.get("scheme", {})
        authors = True
    kind = "state" if scheme == "pbrs" else "action"
    path = f"pba_bench.paper_potentials:puddle_jump_{'authors_' if authors else ''}{'pbrs' if kind == 'state' else 'pba'}"
    potential = None if scheme == "none" else potentials.resolve(path, kind)
    return (PuddleJumpConfig(**env), potentials.Scheme(scheme, potential, **sch), AcTabularConfig(**algo))


@pytest.mark.parametrize("option", [*OPTIONS, "all"])
@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back"])
def test_compiled_equals_reference_for_every_option(option, scheme):
    env, sch, algo = _configs(option, scheme)
    fast = ac_tabular.train(env, sch, algo, 7, 25)
    ref = ac_tabular.train_reference(env, sch, algo, 7, 25)
    for key in fast.curve:
        assert np.array_equal(fast.curve[key], ref.curve[key]), key
    assert np.array_equal(fast.params["theta"], ref.params["theta"])
    assert np.array_equal(fast.params["V"], ref.params["V"])


@pytest.mark.parametrize("option", OPTIONS)
def test_each_option_changes_the_run(option):
    scheme = "pbrs" if option == "terminal_potential" else "back"  # phi(goal) enters PBRS only
    base = ac_tabular.train(*_configs(None, scheme), 7, 60)
    env, sch, algo = _configs(option, scheme)
    if option == "reversed_alias":  # it matters only through a potential that reads the observation
        sch = _configs("authors_potentials", scheme)[1]
        base = ac_tabular.train(PuddleJumpConfig(max_episode_steps=300), sch, algo, 7, 60)
    changed = ac_tabular.train(env, sch, algo, 7, 60)
    assert not np.array_equal(changed.curve["shaped_return"], base.curve["shaped_return"])


def test_alias_direction_is_a_relabelling_under_potentials_of_the_true_state():
    base = ac_tabular.train(*_configs(None, "back"), 7, 60)
    reversed_ = ac_tabular.train(*_configs("reversed_alias", "back"), 7, 60)
    for key in base.curve:
        assert np.array_equal(base.curve[key], reversed_.curve[key]), key
    twin, mine = pj.state_index(9, 8), pj.state_index(8, 9)  # the shared observation: 89, or 98 reversed
    assert base.params["theta"][twin].any()  # the aliased observation was visited and learned
    assert np.array_equal(base.params["theta"][twin], reversed_.params["theta"][mine])


SETTING_KEYS = {
    "env.puddle": "restart", "env.aliased_cell": [9, 8], "env.goal_reward": 1000.0, "env.max_episode_steps": 1001,
    "scheme.state_potential": "pba_bench.paper_potentials:puddle_jump_authors_pbrs",
    "scheme.action_potential": "pba_bench.paper_potentials:puddle_jump_authors_pba",
    "scheme.terminal_potential": 20.0, "scheme.lookback_start": "start_up",
    "algo.lr_actor": 0.001, "algo.lr_critic": 0.2, "algo.actor_update": "taken_action", "setting": "authors_code",
}


@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back"])
def test_setting_authors_code_sets_every_key_and_a_user_override_still_wins(scheme):
    from omegaconf import OmegaConf

    cfg = compose(["setting=authors_code", f"scheme={scheme}"])
    for key, value in SETTING_KEYS.items():
        assert OmegaConf.select(cfg, key) == value, key
    if scheme == "pbrs":
        assert cfg.scheme.potential == SETTING_KEYS["scheme.state_potential"]
    elif scheme != "none":
        assert cfg.scheme.potential == SETTING_KEYS["scheme.action_potential"]
    build.check(cfg)
    mine = compose(["setting=authors_code", f"scheme={scheme}", "algo.lr_actor=0.5", "env.alias=false"])
    assert mine.algo.lr_actor == 0.5 and mine.env.alias is False and mine.env.puddle == "restart"


MOUNTAIN_CAR_KEYS = {
    "algo.actor_hidden": [40, 40], "algo.critic_hidden": [400, 400], "algo.activation": "elu",
    "algo.init": "glorot_zero_bias", "algo.input_scaling": "standardize", "algo.truncation": "terminal",
    "algo.log_prob": "clipped_density", "algo.lookback_addback": True, "algo.adam": "tf", "algo.critic_loss": "squared",
    "scheme.action_potential": "pba_bench.paper_potentials:mountain_car_authors_pba",
    "scheme.state_potential": "pba_bench.paper_potentials:mountain_car_pbrs",  # the paper's: the notebook has no PBRS
    "algo.lr_actor": 1e-5, "algo.lr_critic": 5.6e-4, "algo.gamma": 0.99, "env.action_cost": 0.1,
    "env.max_episode_steps": 999, "episodes": 250, "setting": "authors_code",
}


@pytest.mark.parametrize("scheme", ["none", "pbrs", "ahead", "back"])
def test_setting_authors_code_on_mountain_car_is_the_notebook_and_touches_no_gridworld_key(scheme):
    from omegaconf import OmegaConf

    cfg = compose(["setting=authors_code", "env=mountain_car", f"scheme={scheme}"])
    for key, value in MOUNTAIN_CAR_KEYS.items():
        assert OmegaConf.select(cfg, key) == value, key
    build.check(cfg)
    paper = compose(["env=mountain_car", f"scheme={scheme}"])
    changed = {k for k in MOUNTAIN_CAR_KEYS if OmegaConf.select(cfg, k) != OmegaConf.select(paper, k)}
    assert changed == {k for k in MOUNTAIN_CAR_KEYS if k.startswith("algo.") and "lr" not in k and "gamma" not in k} | {
        "scheme.action_potential", "setting"}
    mine = compose(["setting=authors_code", "env=mountain_car", "algo.activation=tanh"])
    assert mine.algo.activation == "tanh" and mine.algo.adam == "tf"


def test_each_settings_file_is_an_env_of_config_authors_code():
    from pba_bench import config

    files = {p.stem for p in (Path(__file__).resolve().parents[1] / "conf/setting/authors_code").glob("*.yaml")}
    assert files == set(config.AUTHORS_CODE)


def test_the_notebooks_mountain_car_potential_by_hand():
    # 1 iff v (a - 1) > 0: moving left (v < 0) with a < 1; never at a = 1 or v >= 0
    for v, a, want in [(-0.01, 0.5, 1.0), (-0.01, -1.0, 1.0), (-0.01, 1.0, 0.0), (0.02, -1.0, 0.0),
                       (0.02, 0.5, 0.0), (0.0, -1.0, 0.0)]:
        assert pp.mountain_car_authors_pba(np.array([-0.5, v]), np.array([a]), {}) == want, (v, a)
    assert pp.mountain_car_pba(np.array([-0.5, 0.02]), np.array([0.5]), {}) == 1.0  # the paper's: a v > 0


def test_setting_paper_text_is_the_default():
    from omegaconf import OmegaConf

    assert OmegaConf.to_container(compose(["setting=paper_text"])) == OmegaConf.to_container(compose([]))
    cfg = compose([])
    assert cfg.setting == "paper_text" and cfg.env.puddle == "block" and cfg.env.aliased_cell == [8, 9]
    assert cfg.scheme.lookback_start == "zero" and cfg.algo.actor_update == "softmax"


def test_soft_q_follows_the_env_options():
    from pba_bench.trainers.soft_q import SoftQConfig
    from pba_bench.trainers import soft_q

    def curve(**options):  # a near-uniform soft-Q walker: it walks into the puddle often
        env = PuddleJumpConfig(p_jump=1.0, max_episode_steps=300, **options)
        return soft_q.train(env, "none", SoftQConfig(), 5, 5).curve

    paper, restart = curve(), curve(puddle="restart")
    assert not np.array_equal(restart["env_return"], paper["env_return"])
    assert np.array_equal(curve(puddle="restart")["env_return"], restart["env_return"])
