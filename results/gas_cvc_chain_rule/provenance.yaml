version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/gas_cvc_chain_rule.yaml
study_hash: fnv1a64:3c33c6ad4c37b4e4
profile: null
command:
- /work/paper/bf-2f7dc44
- run
- studies/gas_cvc_chain_rule.yaml
- --jobs
- '1'
- --out
- /work/paper/cvc-chain
