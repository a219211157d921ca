# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr_actor=0.05 lr_critic=0.01: mean return 0.0022 (3 seeds)
# lr_actor=0.05 lr_critic=0.05: mean return 0.0023 (3 seeds)
# lr_actor=0.05 lr_critic=0.2: mean return 0.0023 (3 seeds)
# lr_actor=0.2 lr_critic=0.01: mean return 0.0027 (3 seeds)
# lr_actor=0.2 lr_critic=0.05: mean return 0.0028 (3 seeds)
# lr_actor=0.2 lr_critic=0.2: mean return 0.0030 (3 seeds)
# lr_actor=0.5 lr_critic=0.01: mean return 0.0031 (3 seeds)
# lr_actor=0.5 lr_critic=0.05: mean return 0.0031 (3 seeds)
# lr_actor=0.5 lr_critic=0.2: mean return 0.0031 (3 seeds)
lr_actor: 0.5
lr_critic: 0.01
