version: 0.1.0
commit: 05a809059f424318da6bff87527643f666854308
study: studies/verify_kregime.yaml
study_hash: fnv1a64:5e285b70f42484df
profile: ci
command:
- /tmp/bf-new
- run
- studies/verify_kregime.yaml
- --profile
- ci
- --jobs
- '2'
- --out
- /tmp/ci-new/verify_kregime
