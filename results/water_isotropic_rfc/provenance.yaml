version: 0.1.0
commit: 377ff7d45f2ae97f73a3076e23349617d552b8db
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:0ff7bed3b6de5ff5
profile: null
command:
- /work/paper/bf-1c80e2a
- run
- studies/water_isotropic_rfc.yaml
- --jobs
- '2'
- --out
- /work/exp/s49/wir/out
