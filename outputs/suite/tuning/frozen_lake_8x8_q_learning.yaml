# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr=0.03: mean return 0.0199 (3 seeds)
# lr=0.1: mean return 0.0467 (3 seeds)
# lr=0.3: mean return 0.2100 (3 seeds)
lr: 0.3
