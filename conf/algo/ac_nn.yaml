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
