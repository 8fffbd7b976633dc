version: 0.1.0
commit: aa9d4a73a7eede8c2fda0a0c02af798c8805fb9a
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
