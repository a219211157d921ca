# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr_actor=0.0001 lr_critic=0.001: mean return -200.0000 (3 seeds)
# lr_actor=0.0001 lr_critic=0.003: mean return -200.0000 (3 seeds)
# lr_actor=0.0003 lr_critic=0.001: mean return -200.0000 (3 seeds)
# lr_actor=0.0003 lr_critic=0.003: mean return -200.0000 (3 seeds)
# lr_actor=0.001 lr_critic=0.001: mean return -200.0000 (3 seeds)
# lr_actor=0.001 lr_critic=0.003: mean return -200.0000 (3 seeds)
# lr_actor=0.003 lr_critic=0.001: mean return -200.0000 (3 seeds)
# lr_actor=0.003 lr_critic=0.003: mean return -200.0000 (3 seeds)
lr_actor: 0.0001
lr_critic: 0.001
