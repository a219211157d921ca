# @package _global_
# setting=authors_code: the authors' code (github.com/baicenxiao/Shaping-Advice). What their
# notebooks differ in from the paper's text lives in one file per env, which the env choice picks
# (conf/config.yaml): authors_code/puddle_jump.yaml (AC_Puddle_Jump.ipynb, algo=ac_tabular) and
# authors_code/mountain_car.yaml (AC_Continuous_Mountaincar.ipynb, algo=ac_nn).
setting: authors_code
