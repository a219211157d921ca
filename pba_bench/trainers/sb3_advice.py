"""Look-ahead advice for Stable-Baselines3's DQN (``algo=sb3_dqn scheme=ahead``): biased action selection.

Wiewiora et al.'s look-ahead advice for Q-learning, with a network in place of the table: the
learner acts on Q(s,.) + phi(s,.) and learns from F = gamma*phi(s',a*) - phi(s,a), a* the greedy
action of Q + phi at s'. With DQN's target network Q^-, the TD target of a sampled (s, a, r, s') is

    y = r + gamma * (1 - done) * max_a' (Q^-(s',a') + phi(s',a')) - phi(s, a),

so Q + phi is exactly the value a plain DQN from Q0 + phi would learn (Wiewiora's equivalence).
``AdvisedDQNPolicy`` takes the argmax of Q + phi wherever SB3 asks its policy for the greedy
action: while collecting (the 1 - epsilon branch of DQN's exploration), in evaluation and in
``predict``. SB3 gives a policy observations without their ``info``, so the potential is called
with info = {} here; DQN's n-step returns (``n_steps`` > 1) would need F summed over n steps and
are refused for this scheme.
"""

from __future__ import annotations

import numpy as np
import torch as th
from stable_baselines3 import DQN
from stable_baselines3.dqn.policies import DQNPolicy
from torch.nn import functional as F

from pba_bench.potentials import Potential


def advice_table(potential: Potential, obs: th.Tensor, n_actions: int) -> th.Tensor:
    """phi(obs_i, a) for every row i and action a, as a float32 tensor (batch, n_actions), info = {}."""
    rows = obs.detach().cpu().numpy()
    if rows.ndim > 1 and rows.shape[-1] == 1 and np.issubdtype(rows.dtype, np.integer):
        rows = rows[..., 0]  # Discrete observations come as (batch, 1) from the replay buffer
    table = np.stack([potential.many(rows, np.full(len(rows), a), {}) for a in range(n_actions)], axis=1)
    return th.as_tensor(table, dtype=th.float32, device=obs.device)


class AdvisedDQNPolicy(DQNPolicy):
    """DQN's MLP policy whose greedy action is the argmax of Q(s,.) + phi(s,.) (``potential``, set by
    ``AdvisedDQN``)."""

    potential: Potential | None = None

    def _predict(self, obs, deterministic: bool = True) -> th.Tensor:
        q_values = self.q_net(obs)
        return (q_values + advice_table(self.potential, obs, q_values.shape[1])).argmax(dim=1).reshape(-1)


class AdvisedDQN(DQN):
    """DQN with look-ahead advice: its policy acts on Q + phi, its target is the module docstring's ``y``."""

    policy_aliases = {"MlpPolicy": AdvisedDQNPolicy}

    def __init__(self, *args, potential: Potential | None = None, **kwargs):
        self.potential = potential
        super().__init__(*args, **kwargs)
        if getattr(self, "policy", None) is not None:  # SB3's load builds the model first, without it
            self.policy.potential = potential

    def _excluded_save_params(self) -> list[str]:
        # The potential is a function of the run's config, given again on load (``sb3.load_model``).
        return [*super()._excluded_save_params(), "potential"]

    def advised_target(self, batch) -> th.Tensor:
        """y = r + gamma (1 - done) max_a' (Q^-(s',a') + phi(s',a')) - phi(s,a) of a replay batch, (batch, 1)."""
        n_actions = int(self.action_space.n)
        with th.no_grad():
            advised_next = self.q_net_target(batch.next_observations) + advice_table(
                self.potential, batch.next_observations, n_actions)
            best_next = advised_next.max(dim=1).values.reshape(-1, 1)
            phi_now = th.gather(advice_table(self.potential, batch.observations, n_actions), 1, batch.actions.long())
            return batch.rewards + (1 - batch.dones) * self.gamma * best_next - phi_now

    def train(self, gradient_steps: int, batch_size: int = 100) -> None:
        """SB3's DQN update with the look-ahead target (one-step returns)."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        losses = []
        for _ in range(gradient_steps):
            batch = self.replay_buffer.sample(batch_size, env=self._vec_normalize_env)
            target = self.advised_target(batch)
            current = th.gather(self.q_net(batch.observations), 1, batch.actions.long())
            loss = F.smooth_l1_loss(current, target)
            losses.append(loss.item())
            self.policy.optimizer.zero_grad()
            loss.backward()
            th.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
            self.policy.optimizer.step()
        self._n_updates += gradient_steps
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/loss", float(np.mean(losses)))
