version: 0.1.0
commit: 72a1ff5835f55bc4c200ed10e007e7c783f2fcab
study: studies/water_zeta.yaml
study_hash: fnv1a64:9ddc59463ca01d69
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_zeta.yaml
- --profile
- ci
- --out
- target/ci-results/water_zeta
