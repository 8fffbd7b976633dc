version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:0ff7bed3b6de5ff5
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_isotropic_rfc.yaml
- --profile
- ci
- --out
- target/ci-results/water_isotropic_rfc
