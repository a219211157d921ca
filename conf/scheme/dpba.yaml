# DPBA (Harutyunyan et al. 2015): a potential Phi learned by SARSA on -R' (scheme.advice_reward),
# F = gamma*Phi_{t+1}(s',a') - Phi_t(s,a). algo=q_learning | sarsa.
defaults:
  - scheme_schema
  - _self_

name: dpba
advice_reward: ${oc.select:env.advice_reward,null}  # R'(obs, action, next_obs) -> float, pkg.module:function
advice_lr: 0.1       # beta, the rate of Phi
acts_on: q           # q: act on Q (eq. 17, "uncorrected") | q_plus_phi: act on Q + Phi ("corrected")
