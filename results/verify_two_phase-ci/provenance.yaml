version: 0.1.0
commit: b1569712b47e29006fdd7128f29bcf65f7d7089d
study: studies/verify_two_phase.yaml
study_hash: fnv1a64:8f1402531c459148
profile: ci
command:
- ./target/release/bentofrac
- run
- studies/verify_two_phase.yaml
- --profile
- ci
- --out
- results/verify_two_phase-ci
