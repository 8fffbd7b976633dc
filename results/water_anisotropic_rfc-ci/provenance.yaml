version: 0.1.0
commit: 28504493a38c63fb78b1c77ef3038ec785a0473e
study: studies/water_anisotropic_rfc.yaml
study_hash: fnv1a64:d1c86aec3d8afa25
profile: ci
command:
- /tmp/bf-final
- run
- studies/water_anisotropic_rfc.yaml
- --profile
- ci
- --out
- /tmp/cmp2/water_anisotropic_rfc
