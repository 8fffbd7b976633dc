version: 0.1.0
commit: 108b33e1de7091ec7bf8c8dbcebc38b56116310a
study: studies/water_75_rate_x10.yaml
study_hash: fnv1a64:c75e8a1a9c291155
profile: null
command:
- /tmp/h/bf37
- run
- studies/water_75_rate_x10.yaml
- --jobs
- '1'
- --out
- /tmp/paper/w75x10
