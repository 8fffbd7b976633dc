version: 0.1.0
commit: 9d0fd2c33e0f21af46e72c48760643e2ab5be485
study: studies/verify_two_phase.yaml
study_hash: fnv1a64:f0d08dceafbcfc79
profile: ci
command:
- ./target/release/bentofrac
- run
- studies/verify_two_phase.yaml
- --profile
- ci
- --out
- results/verify_two_phase-ci
