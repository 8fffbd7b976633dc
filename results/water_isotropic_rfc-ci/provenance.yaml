version: 0.1.0
commit: 72a1ff5835f55bc4c200ed10e007e7c783f2fcab
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:8f5d0e04dbf43a60
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_isotropic_rfc.yaml
- --profile
- ci
- --out
- target/ci-results/water_isotropic_rfc
