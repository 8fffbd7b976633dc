version: 0.1.0
commit: 108b33e1de7091ec7bf8c8dbcebc38b56116310a
study: studies/verify_kregime.yaml
study_hash: fnv1a64:00761bf3283c4532
profile: null
command:
- /tmp/h/bf37
- run
- studies/verify_kregime.yaml
- --jobs
- '1'
- --out
- /tmp/paper/vkreg
