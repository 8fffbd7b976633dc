version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/verify_two_phase.yaml
study_hash: fnv1a64:fa38dd947a7f253b
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/verify_two_phase.yaml
- --profile
- ci
- --out
- target/ci-results/verify_two_phase
