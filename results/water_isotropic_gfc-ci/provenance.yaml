version: 0.1.0
commit: 72a1ff5835f55bc4c200ed10e007e7c783f2fcab
study: studies/water_isotropic_gfc.yaml
study_hash: fnv1a64:2cfb137222b2dc63
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_isotropic_gfc.yaml
- --profile
- ci
- --out
- target/ci-results/water_isotropic_gfc
