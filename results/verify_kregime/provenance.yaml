version: 0.1.0
commit: 2ffcb685a4de71ea735dd6769f5c038f035bb2eb
study: studies/verify_kregime.yaml
study_hash: fnv1a64:00761bf3283c4532
profile: null
command:
- /tmp/bf_b
- run
- studies/verify_kregime.yaml
- --jobs
- '1'
- --out
- /tmp/kr/full
