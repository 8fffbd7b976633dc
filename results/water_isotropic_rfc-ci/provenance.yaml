version: 0.1.0
commit: 28504493a38c63fb78b1c77ef3038ec785a0473e
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:8f5d0e04dbf43a60
profile: ci
command:
- /tmp/bf-final
- run
- studies/water_isotropic_rfc.yaml
- --profile
- ci
- --out
- /tmp/cmp2/water_isotropic_rfc
