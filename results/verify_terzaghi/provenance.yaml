version: 0.1.0
commit: 108b33e1de7091ec7bf8c8dbcebc38b56116310a
study: studies/verify_terzaghi.yaml
study_hash: fnv1a64:2633fae48c971887
profile: null
command:
- /tmp/h/bf37
- run
- studies/verify_terzaghi.yaml
- --jobs
- '1'
- --out
- /tmp/paper/vterz
