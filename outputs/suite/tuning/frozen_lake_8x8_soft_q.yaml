# scheme=none only; the highest seed-averaged mean env return over all training episodes wins
# lr=0.1 alpha=0.01: mean return 0.0006 (3 seeds)
# lr=0.1 alpha=0.05: mean return 0.0003 (3 seeds)
# lr=0.1 alpha=0.2: mean return 0.0007 (3 seeds)
# lr=0.3 alpha=0.01: mean return 0.0002 (3 seeds)
# lr=0.3 alpha=0.05: mean return 0.0002 (3 seeds)
# lr=0.3 alpha=0.2: mean return 0.0002 (3 seeds)
lr: 0.1
alpha: 0.2
