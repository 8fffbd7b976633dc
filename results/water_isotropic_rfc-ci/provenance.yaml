version: 0.1.0
commit: b1569712b47e29006fdd7128f29bcf65f7d7089d
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:8f5d0e04dbf43a60
profile: ci
command:
- /tmp/bf-ci
- run
- studies/water_isotropic_rfc.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci-runs/water_isotropic_rfc
