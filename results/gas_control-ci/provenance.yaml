version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/gas_control.yaml
study_hash: fnv1a64:7711529f45248f1e
profile: ci
command:
- /tmp/bf
- run
- studies/gas_control.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci/gas_control
