version: 0.1.0
commit: b1569712b47e29006fdd7128f29bcf65f7d7089d
study: studies/water_anisotropic_rfc.yaml
study_hash: fnv1a64:d1c86aec3d8afa25
profile: ci
command:
- /tmp/bf-ci
- run
- studies/water_anisotropic_rfc.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci-runs/water_anisotropic_rfc
