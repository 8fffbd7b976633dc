version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/water_zeta.yaml
study_hash: fnv1a64:7c77cf63f4f3ba60
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_zeta.yaml
- --profile
- ci
- --out
- target/ci-results/water_zeta
