# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr_actor=0.0001 lr_critic=0.001: mean return 325.2633 (3 seeds)
# lr_actor=0.0001 lr_critic=0.003: mean return 252.7075 (3 seeds)
# lr_actor=0.0003 lr_critic=0.001: mean return 374.4558 (3 seeds)
# lr_actor=0.0003 lr_critic=0.003: mean return 248.6067 (3 seeds)
# lr_actor=0.001 lr_critic=0.001: mean return 178.2867 (3 seeds)
# lr_actor=0.001 lr_critic=0.003: mean return 181.2517 (3 seeds)
# lr_actor=0.003 lr_critic=0.001: mean return 64.1583 (3 seeds)
# lr_actor=0.003 lr_critic=0.003: mean return 9.5617 (3 seeds)
lr_actor: 0.0003
lr_critic: 0.001
