# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr=0.03: mean return 0.0157 (3 seeds)
# lr=0.1: mean return 0.1244 (3 seeds)
# lr=0.3: mean return 0.1912 (3 seeds)
lr: 0.3
