version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/water_75_rate_x10.yaml
study_hash: fnv1a64:c75e8a1a9c291155
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_75_rate_x10.yaml
- --profile
- ci
- --out
- target/ci-results/water_75_rate_x10
