version: 0.1.0
commit: b1569712b47e29006fdd7128f29bcf65f7d7089d
study: studies/verify_kregime.yaml
study_hash: fnv1a64:5e285b70f42484df
profile: ci
command:
- /tmp/bf-ci
- run
- studies/verify_kregime.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci-runs/verify_kregime
