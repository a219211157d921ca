# @package _global_
# setting=authors_code env=mountain_car: the authors' notebook AC_Continuous_Mountaincar.ipynb
# (github.com/baicenxiao/Shaping-Advice, cell 0), for algo=ac_nn. The notebook runs look-back and
# plain A2C only; under this setting PBRS and look-ahead use its networks and its phi, and PBRS the
# paper's phi(s) = position + 2: that part is ours. Learning rates (1e-5 / 5.6e-4), gamma 0.99,
# the action cost 0.1, 999 steps and 250 episodes are the notebook's and already the defaults.
setting: authors_code
scheme:
  action_potential: pba_bench.paper_potentials:mountain_car_authors_pba  # 1 if v (a - 1) > 0
algo:
  actor_hidden: [40, 40]          # 2 -> 40 ELU -> 40 ELU -> mu, sigma
  critic_hidden: [400, 400]       # 2 -> 400 ELU -> 400 ELU -> V
  activation: elu
  init: glorot_zero_bias          # TF1's dense default (the xavier initialiser lands in use_bias)
  input_scaling: standardize      # StandardScaler on 10,000 observation_space.sample() draws
  truncation: terminal            # the 999-step done is terminal: target = reward
  log_prob: clipped_density       # -log(prob(clipped a) + 1e-5) * delta
  lookback_addback: true          # td_error += phi(s_-1, a_-1) / gamma for the actor
  adam: tf                        # tf.train.AdamOptimizer (epsilon-hat)
  critic_loss: squared            # tf.squared_difference(V, target)
