version: 0.1.0
commit: 16105af14912e77b188d5a9f79b0fc1c9a32eb38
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
