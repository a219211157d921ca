# Neural AC-PBA (Algorithm AC-PBA with MLPs), batched across runs; the paper's mountain-car settings.
defaults:
  - ac_nn_schema
  - _self_

name: ac_nn
lr_actor: 1.0e-5     # alpha_theta (paper), Adam
lr_critic: 5.6e-4    # alpha_omega (paper), Adam
gamma: 0.99          # paper
hidden: [64, 64]     # two tanh layers of 64 for both the policy and the critic
dtype: float32
# How the authors' mountain-car notebook differs, one key each (docs/configuration.md#ac_nn; its
# choice is the second of each list; the defaults are this trainer's behaviour from before the keys):
actor_hidden: null         # the policy's layer sizes (null: hidden)
critic_hidden: null        # the critic's layer sizes (null: hidden)
activation: tanh           # tanh | elu | relu
init: torch_default        # torch_default | glorot_zero_bias
input_scaling: env         # env (the env's fixed map) | standardize (mean and std of uniform draws of the box)
truncation: bootstrap      # bootstrap | terminal: what a time-limit end does to the TD target
log_prob: unclipped        # unclipped | clipped_density: log(density at the clipped action + 1e-5)
lookback_addback: false    # scheme=back: actor target delta + phi(s_-1, a_-1) / gamma
adam: torch                # torch | tf: TF1's Adam (epsilon-hat form)
critic_loss: half_squared  # half_squared | squared (the gradient of delta^2: twice it)
