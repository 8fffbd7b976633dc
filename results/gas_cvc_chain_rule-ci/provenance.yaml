version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/gas_cvc_chain_rule.yaml
study_hash: fnv1a64:3c33c6ad4c37b4e4
profile: ci
command:
- /tmp/bf
- run
- studies/gas_cvc_chain_rule.yaml
- --profile
- ci
- --out
- /tmp/ci/cvc_chain
