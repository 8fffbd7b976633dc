version: 0.1.0
commit: c3746d4b3a3797fc9bbf6352ea4dec1919424c75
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
