version: 0.1.0
commit: 108b33e1de7091ec7bf8c8dbcebc38b56116310a
study: studies/verify_two_phase.yaml
study_hash: fnv1a64:fa38dd947a7f253b
profile: null
command:
- /tmp/h/bf37
- run
- studies/verify_two_phase.yaml
- --jobs
- '1'
- --out
- /tmp/paper/v2p
