version: 0.1.0
commit: 28504493a38c63fb78b1c77ef3038ec785a0473e
study: studies/verify_kregime.yaml
study_hash: fnv1a64:5e285b70f42484df
profile: ci
command:
- /tmp/bf-final
- run
- studies/verify_kregime.yaml
- --profile
- ci
- --out
- /tmp/cmp2/verify_kregime
