version: 0.1.0
commit: 377ff7d45f2ae97f73a3076e23349617d552b8db
study: h2x5/mcx.yaml
study_hash: fnv1a64:cd4071d4dea7f79c
profile: null
command:
- /work/paper/bf-1c80e2a
- run
- h2x5/mcx.yaml
- --only
- refine=2
- --jobs
- '1'
- --out
- h2x5/out
