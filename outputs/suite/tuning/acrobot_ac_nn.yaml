# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr_actor=0.0001 lr_critic=0.001: mean return -497.8089 (3 seeds)
# lr_actor=0.0001 lr_critic=0.003: mean return -497.8556 (3 seeds)
# lr_actor=0.0003 lr_critic=0.001: mean return -498.9533 (3 seeds)
# lr_actor=0.0003 lr_critic=0.003: mean return -498.5200 (3 seeds)
# lr_actor=0.001 lr_critic=0.001: mean return -499.8356 (3 seeds)
# lr_actor=0.001 lr_critic=0.003: mean return -498.8911 (3 seeds)
# lr_actor=0.003 lr_critic=0.001: mean return -500.0000 (3 seeds)
# lr_actor=0.003 lr_critic=0.003: mean return -500.0000 (3 seeds)
lr_actor: 0.0001
lr_critic: 0.001
