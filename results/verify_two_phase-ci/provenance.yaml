version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/verify_two_phase.yaml
study_hash: fnv1a64:331f980a750bcb59
profile: ci
command:
- /tmp/bf
- run
- studies/verify_two_phase.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci/verify_two_phase
