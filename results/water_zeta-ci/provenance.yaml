version: 0.1.0
commit: b1569712b47e29006fdd7128f29bcf65f7d7089d
study: studies/water_zeta.yaml
study_hash: fnv1a64:9ddc59463ca01d69
profile: ci
command:
- /tmp/bf-ci
- run
- studies/water_zeta.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci-runs/water_zeta
