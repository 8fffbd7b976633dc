version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/drafts/gas_initial_stress.yaml
study_hash: fnv1a64:1e399035a0e57d7e
profile: ci
command:
- /tmp/bf
- run
- studies/drafts/gas_initial_stress.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci/gas_initial_stress
