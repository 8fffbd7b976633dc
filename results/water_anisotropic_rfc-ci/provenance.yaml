version: 0.1.0
commit: 435752c53232dd8bcb37b8cee0d3a3c7e9688ade
study: studies/water_anisotropic_rfc.yaml
study_hash: fnv1a64:d1c86aec3d8afa25
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_anisotropic_rfc.yaml
- --profile
- ci
- --out
- target/ci-results/water_anisotropic_rfc
