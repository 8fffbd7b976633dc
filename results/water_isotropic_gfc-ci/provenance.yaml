version: 0.1.0
commit: 28504493a38c63fb78b1c77ef3038ec785a0473e
study: studies/water_isotropic_gfc.yaml
study_hash: fnv1a64:2cfb137222b2dc63
profile: ci
command:
- /tmp/bf-final
- run
- studies/water_isotropic_gfc.yaml
- --profile
- ci
- --out
- /tmp/cmp2/water_isotropic_gfc
